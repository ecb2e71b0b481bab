#ifndef grainfrac_core_voigt_h
#define grainfrac_core_voigt_h

namespace GrainFrac
{
  /**
   * The six independent components of a symmetric 3x3 tensor in the order
   * of GrainFrac's output (Voigt's): xx, yy, zz, yz, xz, xy, each as its
   * (row, column) and as the suffix of its output name.
   */
  constexpr unsigned int voigt_pairs[6][2] =
    {{0, 0}, {1, 1}, {2, 2}, {1, 2}, {0, 2}, {0, 1}};

  constexpr const char *voigt_names[6] = {"xx", "yy", "zz", "yz", "xz", "xy"};
} // namespace GrainFrac

#endif
