#include <grainfrac/simulator/simulator.h>
#include <grainfrac/simulator/simulator_access.h>

namespace GrainFrac
{
  double
  SimulatorAccess::time() const
  {
    return simulator.state.time;
  }

  unsigned int
  SimulatorAccess::step() const
  {
    return simulator.state.step;
  }

  double
  SimulatorAccess::time_step() const
  {
    return simulator.state.dt;
  }

  const GrainAssembly &
  SimulatorAccess::assembly() const
  {
    return simulator.grain_assembly;
  }

  const DofLayout &
  SimulatorAccess::dof_layout() const
  {
    return simulator.grain_assembly.layout();
  }

  const dealii::DoFHandler<3> &
  SimulatorAccess::dof_handler() const
  {
    return simulator.grain_assembly.dof_handler();
  }

  const dealii::parallel::distributed::Triangulation<3> &
  SimulatorAccess::mesh() const
  {
    return simulator.grain_assembly.mesh();
  }

  const ElasticGrainOperator &
  SimulatorAccess::grains() const
  {
    return simulator.grain_assembly.grains();
  }

  const GrainMap &
  SimulatorAccess::grain_map() const
  {
    return simulator.grain_assembly.grain_map();
  }

  const GrainNodeTies &
  SimulatorAccess::node_ties() const
  {
    return simulator.grain_assembly.ties();
  }

  unsigned long long
  SimulatorAccess::n_global_interfaces() const
  {
    return simulator.interface_count;
  }

  bool
  SimulatorAccess::inserts_interfaces() const
  {
    return simulator.inserting;
  }

  double
  SimulatorAccess::insertion_time(const std::uint64_t face_key) const
  {
    return simulator.insertion.insertion_of(face_key).time;
  }

  const GrainMaterials &
  SimulatorAccess::materials() const
  {
    return simulator.model.materials;
  }

  const InterfaceSet &
  SimulatorAccess::interfaces() const
  {
    return simulator.interface_set;
  }

  const InterfaceLaws::InterfaceLaw &
  SimulatorAccess::interface_law() const
  {
    return *simulator.law;
  }

  const BoundaryConditions &
  SimulatorAccess::boundary_conditions() const
  {
    return simulator.loads;
  }

  const AlignedDoubles &
  SimulatorAccess::displacement() const
  {
    return simulator.state.d;
  }

  const AlignedDoubles &
  SimulatorAccess::velocity() const
  {
    return simulator.state.velocity_at_step;
  }

  double
  SimulatorAccess::kinetic_energy() const
  {
    return simulator.state.kinetic_energy;
  }

  ExactSum
  SimulatorAccess::local_grain_strain_energy() const
  {
    return simulator.local_strain_energy();
  }

  std::map<std::string, ExactSum>
  SimulatorAccess::local_interface_energies() const
  {
    return simulator.local_interface_energies();
  }

  AlignedDoubles
  SimulatorAccess::interface_normal_forces(
    const std::vector<bool> &selected_batches) const
  {
    return simulator.interface_normal_forces(selected_batches);
  }

  const AlignedDoubles &
  SimulatorAccess::mass() const
  {
    return simulator.grain_assembly.grains().lumped_mass();
  }

  double
  SimulatorAccess::damping_dissipation() const
  {
    return sum_over_ranks(simulator.state.local_damping,
                          simulator.mpi_communicator);
  }

  const TimeStepLimits &
  SimulatorAccess::time_step_limits() const
  {
    return simulator.limits;
  }

  MPI_Comm
  SimulatorAccess::communicator() const
  {
    return simulator.mpi_communicator;
  }

  const std::string &
  SimulatorAccess::output_directory() const
  {
    return simulator.parameters.output_directory;
  }

  const std::string &
  SimulatorAccess::output_format() const
  {
    return simulator.parameters.output.format;
  }
} // namespace GrainFrac
