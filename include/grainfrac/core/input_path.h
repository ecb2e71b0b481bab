#ifndef grainfrac_core_input_path_h
#define grainfrac_core_input_path_h

#include <string>

namespace GrainFrac
{
  /**
   * Files named in a parameter file (meshes, pulse tables, plugin libraries)
   * are looked up relative to the folder of that parameter file, so that a
   * case runs from any working directory. Absolute paths stay as they are.
   */
  void
  set_input_directory(const std::string &directory);

  std::string
  resolve_input_path(const std::string &path);
} // namespace GrainFrac

#endif
