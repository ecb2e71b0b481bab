#include <deal.II/base/mpi.h>

#include <grainfrac/output/output_series.h>

#include <fstream>

namespace GrainFrac
{
  namespace
  {
    /** Patches held elsewhere, seen through deal.II's output interface. */
    template <int dim>
    class PatchView : public dealii::DataOutInterface<dim, 3>
    {
    public:
      PatchView(const std::vector<dealii::DataOutBase::Patch<dim, 3>> &patches,
                const std::vector<std::string>                        &names,
                const XdmfSeries::VectorRanges                        &vectors)
          : patches(patches)
          , names(names)
          , vectors(vectors)
      {
      }

    protected:
      const std::vector<dealii::DataOutBase::Patch<dim, 3>> &
      get_patches() const override
      {
        return patches;
      }

      std::vector<std::string>
      get_dataset_names() const override
      {
        return names;
      }

      XdmfSeries::VectorRanges
      get_nonscalar_data_ranges() const override
      {
        return vectors;
      }

    private:
      const std::vector<dealii::DataOutBase::Patch<dim, 3>> &patches;
      const std::vector<std::string>                        &names;
      const XdmfSeries::VectorRanges                        &vectors;
    };
  } // namespace

  OutputSeries::OutputSeries(const std::string &directory,
                             const std::string &stem,
                             MPI_Comm           communicator,
                             const OutputFormat format)
      : directory(directory)
      , stem(stem)
      , communicator(communicator)
      , format(format)
      , xdmf(directory, stem, communicator)
  {
  }

  template <int dim>
  void
  OutputSeries::write(
    const std::vector<dealii::DataOutBase::Patch<dim, 3>> &patches,
    const std::vector<std::string>                        &names,
    const XdmfSeries::VectorRanges                        &vectors,
    const double                                           time,
    const unsigned int                                     step,
    const unsigned int                                     vtu_files)
  {
    if (format == OutputFormat::hdf5)
      {
        xdmf.write(patches, names, vectors, time);
        return;
      }
    PatchView<dim>                view(patches, names, vectors);
    dealii::DataOutBase::VtkFlags flags;
    flags.time  = time;
    flags.cycle = step;
    // zlib's fastest level: deal.II's default, best compression, costs
    // several times the time step of a run in every output (doc/benchmark.md)
    // for files about a third smaller.
    flags.compression_level = dealii::DataOutBase::VtkFlags::best_speed;
    view.set_flags(flags);
    pvd_records.emplace_back(
      time,
      view.write_vtu_with_pvtu_record(
        directory + "/", stem, pvd_records.size(), communicator, 5, vtu_files));
    if (dealii::Utilities::MPI::this_mpi_process(communicator) == 0)
      {
        std::ofstream pvd(directory + "/" + stem + ".pvd");
        dealii::DataOutBase::write_pvd_record(pvd, pvd_records);
      }
  }

  template void
  OutputSeries::write<2>(const std::vector<dealii::DataOutBase::Patch<2, 3>> &,
                         const std::vector<std::string> &,
                         const XdmfSeries::VectorRanges &,
                         double,
                         unsigned int,
                         unsigned int);
  template void
  OutputSeries::write<3>(const std::vector<dealii::DataOutBase::Patch<3, 3>> &,
                         const std::vector<std::string> &,
                         const XdmfSeries::VectorRanges &,
                         double,
                         unsigned int,
                         unsigned int);
} // namespace GrainFrac
