#ifndef grainfrac_output_xdmf_series_h
#define grainfrac_output_xdmf_series_h

#include <deal.II/base/data_out_base.h>

#include <mpi.h>

#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace GrainFrac
{
  /**
   * A time series in HDF5 with an XDMF index, the `Output/Format = hdf5'
   * alternative to .pvd/.pvtu/.vtu: one `<stem>_NNNNN.h5' per output time,
   * written by all ranks together (parallel HDF5), whatever their number,
   * and `<stem>.xdmf', which lists every time with its mesh and fields.
   *
   * It takes deal.II's intermediate patches (of DataOut, or built by hand),
   * so the fields are those of the VTU output. Each patch becomes one cell
   * (hexahedron or quadrilateral) with its own vertices: the fields are
   * discontinuous between cells, as in the VTU files. Ranks without patches
   * take part with no rows (deal.II's own HDF5 writer cannot, issue
   * dealii/dealii#13404). The .xdmf names the .h5 files by bare names,
   * relative to itself.
   */
  class XdmfSeries
  {
  public:
    using VectorRanges = std::vector<std::tuple<
      unsigned int,
      unsigned int,
      std::string,
      dealii::DataComponentInterpretation::DataComponentInterpretation>>;

    XdmfSeries(const std::string &directory,
               const std::string &stem,
               MPI_Comm           communicator);

    /**
     * Writes one time: @p component_names name each data row of the patches
     * (as DataOutInterface::get_dataset_names()), @p vectors the ranges that
     * form vectors. Collective. A time at which no rank has a patch is not
     * written.
     */
    template <int dim>
    void
    write(const std::vector<dealii::DataOutBase::Patch<dim, 3>> &patches,
          const std::vector<std::string> &component_names,
          const VectorRanges             &vectors,
          double                          time);

    /** (time, XDMF grid) of every time written, for a checkpoint. */
    const std::vector<std::pair<double, std::string>> &
    written_records() const
    {
      return records;
    }

    void
    continue_records(
      const std::vector<std::pair<double, std::string>> &earlier_records)
    {
      records = earlier_records;
    }

  private:
    std::string                                 directory;
    std::string                                 stem;
    MPI_Comm                                    communicator;
    std::vector<std::pair<double, std::string>> records;
  };
} // namespace GrainFrac

#endif
