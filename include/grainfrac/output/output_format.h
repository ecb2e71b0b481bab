#ifndef grainfrac_output_output_format_h
#define grainfrac_output_output_format_h

#include <string>

namespace GrainFrac
{
  /** The file format of solution and crack output (`Output/Format'). */
  enum class OutputFormat
  {
    vtu, // .pvd + .pvtu + a .vtu piece per rank
    hdf5 // .xdmf + one .h5 per output time (parallel HDF5)
  };

  /** The format named by the text of `Output/Format'. */
  inline OutputFormat
  output_format(const std::string &name)
  {
    return name == "hdf5" ? OutputFormat::hdf5 : OutputFormat::vtu;
  }
} // namespace GrainFrac

#endif
