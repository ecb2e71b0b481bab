#ifndef grainfrac_output_summary_values_h
#define grainfrac_output_summary_values_h

#include <grainfrac/checkpoint/saved_state.h>
#include <grainfrac/output/history_file.h>

#include <string>
#include <utility>
#include <vector>

namespace GrainFrac
{
  /** How summary.json condenses a column of history.csv. */
  enum class SummaryKind
  {
    maximum,           // the largest value (energies, a strength's rise)
    largest_magnitude, // the largest |value| (signed forces, errors)
    final              // the last value (running peaks, counts, flags)
  };

  /**
   * The "summary" entries of summary.json: one value per history column,
   * condensed as the postprocessor that adds the column declares
   * (Postprocessor::summary_kind()), updated at every history row.
   */
  class SummaryValues
  {
  public:
    /** Folds in a history row; @p kinds has one entry per column. */
    void
    add_row(const HistoryColumns           &columns,
            const std::vector<SummaryKind> &kinds);

    const std::vector<std::pair<std::string, double>> &
    values() const
    {
      return entries;
    }

    /** The values, exactly, for a checkpoint. */
    void
    save_state(SavedState &state) const;

    /** Continues the summary of a run restarted from a checkpoint. */
    void
    load_state(const SavedState &state);

  private:
    std::vector<std::pair<std::string, double>> entries;
  };
} // namespace GrainFrac

#endif
