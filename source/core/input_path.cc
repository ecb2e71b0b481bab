#include <grainfrac/core/input_path.h>

#include <filesystem>

namespace GrainFrac
{
  namespace
  {
    std::string &
    input_directory()
    {
      static std::string directory = ".";
      return directory;
    }
  } // namespace

  void
  set_input_directory(const std::string &directory)
  {
    input_directory() = directory.empty() ? "." : directory;
  }

  std::string
  resolve_input_path(const std::string &path)
  {
    const std::filesystem::path given(path);
    if (path.empty() || given.is_absolute())
      return path;
    return (std::filesystem::path(input_directory()) / given).string();
  }
} // namespace GrainFrac
