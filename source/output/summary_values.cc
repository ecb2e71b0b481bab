#include <grainfrac/core/error.h>
#include <grainfrac/output/summary_values.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace GrainFrac
{
  void
  SummaryValues::add_row(const HistoryColumns           &columns,
                         const std::vector<SummaryKind> &kinds)
  {
    const bool first = entries.empty();
    if (first)
      for (const auto &column : columns)
        entries.emplace_back(column.first, column.second);
    require(entries.size() == columns.size() && kinds.size() == columns.size(),
            "summary.json: a postprocessor changed its number of columns.");
    for (std::size_t i = 0; i < columns.size(); ++i)
      {
        double      &summary = entries[i].second;
        const double value   = columns[i].second;
        switch (kinds[i])
          {
            case SummaryKind::maximum:
              summary = first ? value : std::max(summary, value);
              break;
            case SummaryKind::largest_magnitude:
              summary = std::max(first ? 0. : summary, std::abs(value));
              break;
            case SummaryKind::final:
              summary = value;
              break;
          }
      }
  }

  void
  SummaryValues::save_state(SavedState &state) const
  {
    std::string         names;
    std::vector<double> values;
    for (const auto &[name, value] : entries)
      {
        names += name + '\n';
        values.push_back(value);
      }
    state["summary_names"]  = names;
    state["summary_values"] = exact_text(values);
  }

  void
  SummaryValues::load_state(const SavedState &state)
  {
    const auto values =
      exact_values(saved_entry(state, "summary_values"), "summary_values");
    std::istringstream names(saved_entry(state, "summary_names"));
    entries.clear();
    for (const double value : values)
      {
        std::string name;
        std::getline(names, name);
        entries.emplace_back(name, value);
      }
  }
} // namespace GrainFrac
