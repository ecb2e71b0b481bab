#ifndef grainfrac_core_axis_h
#define grainfrac_core_axis_h

#include <string>

namespace GrainFrac
{
  /**
   * The index 0, 1, 2 of a coordinate axis named "x", "y" or "z", as the
   * parameters' Selection patterns give it; the pattern has already
   * refused any other name.
   */
  inline unsigned int
  axis_index(const std::string &name)
  {
    return name == "x" ? 0 : (name == "y" ? 1 : 2);
  }
} // namespace GrainFrac

#endif
