#ifndef grainfrac_benchmarks_flop_counter_h
#define grainfrac_benchmarks_flop_counter_h

#include <grainfrac/core/dof_layout.h>
#include <grainfrac/grains/elastic_kernel.h>
#include <grainfrac/interfaces/interface_kernel.h>
#include <grainfrac/interfaces/linear_elastic_law.h>

#include <cstdint>

namespace GrainFrac
{
  namespace Benchmarks
  {
    /**
     * A double that counts the floating-point operations done on it: +, -,
     * * and / count one each (a fused multiply-add is two, as in every
     * flop count), a sign change or a select none. The kernels' arithmetic
     * is written once as templates on their number type (ElasticKernel,
     * InterfaceKernel::jump_at_point(), LinearElasticLaw::
     * elastic_traction()), so that running them on this type counts the
     * operations of the production code, one lane's worth; what the
     * compiler folds (products of constant shape values) is folded here too,
     * because those are plain doubles.
     */
    struct CountedDouble
    {
      double value = 0;

      CountedDouble() = default;

      // Implicit, as a double converts to a vector lane: constants are free.
      CountedDouble(const double v)
          : value(v)
      {
      }

      static inline std::uint64_t operations = 0;
    };

    inline CountedDouble
    counted(const double value)
    {
      ++CountedDouble::operations;
      return {value};
    }

    inline CountedDouble
    operator+(const CountedDouble a, const CountedDouble b)
    {
      return counted(a.value + b.value);
    }

    inline CountedDouble
    operator-(const CountedDouble a, const CountedDouble b)
    {
      return counted(a.value - b.value);
    }

    inline CountedDouble
    operator*(const CountedDouble a, const CountedDouble b)
    {
      return counted(a.value * b.value);
    }

    inline CountedDouble
    operator/(const CountedDouble a, const CountedDouble b)
    {
      return counted(a.value / b.value);
    }

    inline CountedDouble
    operator-(const CountedDouble a)
    {
      return {-a.value};
    }

    inline CountedDouble &
    operator+=(CountedDouble &a, const CountedDouble b)
    {
      return a = a + b;
    }

    inline CountedDouble &
    operator-=(CountedDouble &a, const CountedDouble b)
    {
      return a = a - b;
    }

    inline CountedDouble &
    operator*=(CountedDouble &a, const CountedDouble b)
    {
      return a = a * b;
    }

    inline CountedDouble
    select_non_negative(const CountedDouble condition,
                        const CountedDouble if_true,
                        const CountedDouble if_false)
    {
      return condition.value >= 0 ? if_true : if_false;
    }

    /** The operations of @p work on counted numbers. */
    template <typename Work>
    std::uint64_t
    count_operations(const Work &work)
    {
      const std::uint64_t before = CountedDouble::operations;
      work();
      return CountedDouble::operations - before;
    }

    /**
     * Flops of one cell's grain force (ElasticKernel::apply_batch), affine
     * or general: the same count, since the general kernel only reads a
     * different inverse Jacobian at each point.
     */
    inline std::uint64_t
    grain_flops_per_cell()
    {
      return count_operations([]() {
        CountedDouble u[24], force[24], geometry[10 * 8];
        for (unsigned int i = 0; i < 24; ++i)
          u[i] = 1e-6 * (i + 1);
        for (unsigned int i = 0; i < 10 * 8; ++i)
          geometry[i] = (i % 10) % 4 == 0 ? 1e3 : 0.;
        ElasticKernel::apply_batch<false>(
          u, geometry, CountedDouble(1e10), CountedDouble(2e10), force);
      });
    }

    /**
     * Flops of one interface of the linear law in the shared face loop
     * (InterfaceKernel::loop() with Gauss points): the 12 jumps at the face
     * nodes, at each of the 4 points the interpolated jump, the law and the
     * weight, the nodal forces, and their 24 additions into the two cells.
     * The cohesive law's elastic path does this law's arithmetic and more,
     * so for it the count is a lower bound.
     */
    inline std::uint64_t
    linear_interface_flops_per_face()
    {
      return count_operations([]() {
        CountedDouble node_jump[4][3], weighted[4][3], node_force[4][3];
        for (unsigned int v = 0; v < 4; ++v)
          for (unsigned int c = 0; c < 3; ++c)
            node_jump[v][c] =
              CountedDouble(1e-6 * (v + c)) - CountedDouble(1e-7 * v);
        const CountedDouble normal[3] = {0.6, 0.8, 0.};
        for (unsigned int q = 0; q < 4; ++q)
          {
            CountedDouble jump[3], traction[3];
            InterfaceKernel::jump_at_point<false>(node_jump, q, jump);
            InterfaceLaws::LinearElasticLaw::elastic_traction(
              jump, normal, {1e12}, {5e11}, {2e13}, traction);
            const CountedDouble jxw = 0.25e-6;
            for (unsigned int c = 0; c < 3; ++c)
              weighted[q][c] = jxw * traction[c];
          }
        InterfaceKernel::nodal_forces<false>(weighted, node_force);
        CountedDouble minus_side[4][3] = {}, plus_side[4][3] = {};
        for (unsigned int v = 0; v < 4; ++v)
          for (unsigned int c = 0; c < 3; ++c)
            {
              minus_side[v][c] += node_force[v][c];
              plus_side[v][c] -= node_force[v][c];
            }
      });
    }

    /**
     * Flops of the undamped lumped update per cell (CentralDifference::
     * update()): v += (dt M^{-1}) f is two products and a sum, d += dt v a
     * product and a sum, for each of the 24 degrees of freedom.
     */
    inline constexpr std::uint64_t update_flops_per_cell =
      DofLayout::dofs_per_cell * 5;
  } // namespace Benchmarks
} // namespace GrainFrac

#endif
