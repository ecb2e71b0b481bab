#ifndef grainfrac_core_gauss_points_h
#define grainfrac_core_gauss_points_h

namespace GrainFrac
{
  /**
   * The two-point Gauss rule on [0, 1], x = 1/2 -+ 1/(2 sqrt 3), weights
   * 1/2: the 2x2x2 cell rule and the 2x2 face rule are its tensor products.
   */
  namespace GaussPoints
  {
    constexpr double low     = 0.21132486540518711775;
    constexpr double high    = 0.78867513459481288225;
    constexpr double both[2] = {low, high};
  } // namespace GaussPoints
} // namespace GrainFrac

#endif
