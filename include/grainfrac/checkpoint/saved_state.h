#ifndef grainfrac_checkpoint_saved_state_h
#define grainfrac_checkpoint_saved_state_h

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace GrainFrac
{
  /**
   * What a plugin saves into a checkpoint and reads back on restart: named
   * values as text (ASPECT's save/load maps). Plugins store only state that
   * is the same on every rank (running peaks, flags, counters); per-point
   * state travels in keyed records (checkpoint_writer.h).
   */
  using SavedState = std::map<std::string, std::string>;

  /**
   * A double as text that reads back to the same bits (17 significant
   * digits; inf and nan included), so that a restart is bitwise.
   */
  std::string
  exact_text(double value);

  /** The inverse of exact_text(); throws an InputError naming @p what. */
  double
  exact_value(const std::string &text, const std::string &what);

  /** Doubles as one line of exact_text() values separated by spaces. */
  std::string
  exact_text(const std::vector<double> &values);

  std::vector<double>
  exact_values(const std::string &text, const std::string &what);

  /**
   * A SavedState as one string (each key and value length-prefixed, so any
   * byte may occur in them), and back.
   */
  std::string
  encode_state(const SavedState &state);

  SavedState
  decode_state(const std::string &text);

  /** The value of @p key in @p state; an InputError names it if missing. */
  const std::string &
  saved_entry(const SavedState &state, const std::string &key);

  /** (time, file) records of a ParaView .pvd series, as text and back. */
  std::string
  encode_records(const std::vector<std::pair<double, std::string>> &records);

  std::vector<std::pair<double, std::string>>
  decode_records(const std::string &text);
} // namespace GrainFrac

#endif
