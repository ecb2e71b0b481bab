#include <grainfrac/checkpoint/saved_state.h>
#include <grainfrac/core/error.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace GrainFrac
{
  std::string
  exact_text(const double value)
  {
    char buffer[40];
    std::snprintf(buffer, sizeof(buffer), "%.17g", value);
    return buffer;
  }

  double
  exact_value(const std::string &text, const std::string &what)
  {
    const char *begin  = text.c_str();
    char       *end    = nullptr;
    errno              = 0;
    const double value = std::strtod(begin, &end);
    // strtod also reports ERANGE for a value that underflows into the
    // subnormal range, which it still returns exactly: a velocity in a wave's
    // exponentially small precursor ahead of its front can be one. Only an
    // overflow is not a value.
    const bool overflow = errno == ERANGE && std::abs(value) == HUGE_VAL;
    require(end != begin && *end == '\0' && !overflow,
            "checkpoint: `" + what + "' holds `" + text +
              "', which is not a number.");
    return value;
  }

  std::string
  exact_text(const std::vector<double> &values)
  {
    std::string text;
    for (const double value : values)
      text += (text.empty() ? "" : " ") + exact_text(value);
    return text;
  }

  std::vector<double>
  exact_values(const std::string &text, const std::string &what)
  {
    std::istringstream  stream(text);
    std::vector<double> values;
    std::string         word;
    while (stream >> word)
      values.push_back(exact_value(word, what));
    return values;
  }

  namespace
  {
    void
    append_field(std::string &text, const std::string &field)
    {
      text += std::to_string(field.size()) + ':' + field;
    }

    std::string
    next_field(const std::string &text, std::size_t &position)
    {
      const std::size_t colon = text.find(':', position);
      require(colon != std::string::npos,
              "checkpoint: a saved state is truncated.");
      const std::size_t length =
        std::stoul(text.substr(position, colon - position));
      require(colon + 1 + length <= text.size(),
              "checkpoint: a saved state is truncated.");
      position = colon + 1 + length;
      return text.substr(colon + 1, length);
    }
  } // namespace

  std::string
  encode_state(const SavedState &state)
  {
    std::string text;
    for (const auto &[key, value] : state)
      {
        append_field(text, key);
        append_field(text, value);
      }
    return text;
  }

  SavedState
  decode_state(const std::string &text)
  {
    SavedState  state;
    std::size_t position = 0;
    while (position < text.size())
      {
        std::string key = next_field(text, position);
        state[key]      = next_field(text, position);
      }
    return state;
  }

  const std::string &
  saved_entry(const SavedState &state, const std::string &key)
  {
    const auto entry = state.find(key);
    require(entry != state.end(),
            "checkpoint: the saved state has no entry `" + key +
              "'; it was written by another version of GrainFrac.");
    return entry->second;
  }

  std::string
  encode_records(const std::vector<std::pair<double, std::string>> &records)
  {
    SavedState state;
    for (std::size_t i = 0; i < records.size(); ++i)
      state[std::to_string(100000000 + i)] =
        exact_text(records[i].first) + ' ' + records[i].second;
    return encode_state(state);
  }

  std::vector<std::pair<double, std::string>>
  decode_records(const std::string &text)
  {
    std::vector<std::pair<double, std::string>> records;
    for (const auto &[index, record] : decode_state(text))
      {
        const std::size_t space = record.find(' ');
        require(space != std::string::npos,
                "checkpoint: an output record is malformed.");
        records.emplace_back(exact_value(record.substr(0, space),
                                         "output record " + index),
                             record.substr(space + 1));
      }
    return records;
  }
} // namespace GrainFrac
