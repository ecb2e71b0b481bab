// The grainfrac executable: a thin shell over the library.
#include <grainfrac/core/command_line.h>

int
main(int argc, char **argv)
{
  return GrainFrac::run_command_line(argc, argv);
}
