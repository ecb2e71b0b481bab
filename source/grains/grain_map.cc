#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <grainfrac/core/error.h>
#include <grainfrac/core/exact_sum.h>
#include <grainfrac/core/key_hash.h>
#include <grainfrac/grains/grain_map.h>
#include <grainfrac/grains/voronoi_seeds.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace GrainFrac
{
  namespace
  {
    using Mesh = dealii::parallel::distributed::Triangulation<3>;

    constexpr std::uint64_t no_grain =
      std::numeric_limits<std::uint64_t>::max();

    double
    equivalent_diameter(const double volume)
    {
      return std::cbrt(6. * volume / M_PI);
    }

    /**
     * The collective "inside the specimen" test of VoronoiSeeds: a point is
     * inside if it lies in some rank's owned cell. Each rank sorts its owned
     * cells' bounding boxes into buckets, so that a point meets a few cells.
     */
    class OwnedCellLocator
    {
    public:
      explicit OwnedCellLocator(const Mesh &mesh)
          : communicator(mesh.get_communicator())
      {
        for (const auto &cell : mesh.active_cell_iterators())
          if (cell->is_locally_owned())
            {
              cells.push_back(cell);
              boxes.push_back(cell->bounding_box());
            }
        if (cells.empty())
          return;
        dealii::Point<3> low  = boxes[0].get_boundary_points().first,
                         high = boxes[0].get_boundary_points().second;
        double mean_extent    = 0;
        for (const auto &box : boxes)
          for (unsigned int c = 0; c < 3; ++c)
            {
              low[c]  = std::min(low[c], box.lower_bound(c));
              high[c] = std::max(high[c], box.upper_bound(c));
              mean_extent += box.side_length(c) / (3. * boxes.size());
            }
        origin = low;
        // About a cell a bucket, but never many more buckets than cells: a
        // rank's part of the mesh can be thin and its bounding box large.
        double box_volume = 1;
        for (unsigned int c = 0; c < 3; ++c)
          box_volume *= high[c] - low[c];
        bucket_size       = std::max({mean_extent,
                                      std::cbrt(box_volume / (8. * cells.size())),
                                      1e-12 * (high - low).norm()});
        std::size_t total = 1;
        for (unsigned int c = 0; c < 3; ++c)
          {
            n_buckets[c] = long((high[c] - low[c]) / bucket_size) + 1;
            total *= n_buckets[c];
          }
        extent_high = high;
        std::vector<std::vector<unsigned int>> members(total);
        for (unsigned int i = 0; i < boxes.size(); ++i)
          {
            const auto first = bucket(boxes[i].get_boundary_points().first);
            const auto last  = bucket(boxes[i].get_boundary_points().second);
            for (long z = first[2]; z <= last[2]; ++z)
              for (long y = first[1]; y <= last[1]; ++y)
                for (long x = first[0]; x <= last[0]; ++x)
                  members[index({{x, y, z}})].push_back(i);
          }
        start.assign(total + 1, 0);
        for (std::size_t b = 0; b < total; ++b)
          start[b + 1] = start[b] + members[b].size();
        entries.reserve(start[total]);
        for (const auto &list : members)
          entries.insert(entries.end(), list.begin(), list.end());
      }

      std::vector<char>
      operator()(const std::vector<dealii::Point<3>> &points) const
      {
        std::vector<unsigned char> inside(points.size(), 0);
        for (std::size_t p = 0; p < points.size() && !cells.empty(); ++p)
          {
            bool outside_range = false;
            for (unsigned int c = 0; c < 3; ++c)
              outside_range = outside_range || points[p][c] < origin[c] ||
                              points[p][c] > extent_high[c];
            if (outside_range)
              continue;
            const std::size_t b = index(bucket(points[p]));
            for (std::size_t e = start[b]; e < start[b + 1] && !inside[p]; ++e)
              inside[p] = boxes[entries[e]].point_inside(points[p]) &&
                          cells[entries[e]]->point_inside(points[p]);
          }
        MPI_Allreduce(MPI_IN_PLACE,
                      inside.data(),
                      inside.size(),
                      MPI_UNSIGNED_CHAR,
                      MPI_MAX,
                      communicator);
        return std::vector<char>(inside.begin(), inside.end());
      }

    private:
      std::array<long, 3>
      bucket(const dealii::Point<3> &p) const
      {
        std::array<long, 3> b;
        for (unsigned int c = 0; c < 3; ++c)
          b[c] =
            std::clamp<long>(long(std::floor((p[c] - origin[c]) / bucket_size)),
                             0,
                             n_buckets[c] - 1);
        return b;
      }
      std::size_t
      index(const std::array<long, 3> &b) const
      {
        return (std::size_t(b[2]) * n_buckets[1] + b[1]) * n_buckets[0] + b[0];
      }

      MPI_Comm                                communicator;
      std::vector<Mesh::active_cell_iterator> cells;
      std::vector<dealii::BoundingBox<3>>     boxes;
      dealii::Point<3>                        origin, extent_high;
      double                                  bucket_size = 1;
      std::array<long, 3>                     n_buckets   = {{1, 1, 1}};
      std::vector<std::size_t>                start;
      std::vector<unsigned int>               entries;
    };

    /** The phase whose share of the cumulative fractions holds @p u. */
    unsigned int
    phase_at(const std::vector<double> &fractions, const double u)
    {
      double cumulative = 0;
      for (unsigned int i = 0; i + 1 < fractions.size(); ++i)
        {
          cumulative += fractions[i];
          if (u < cumulative)
            return i;
        }
      return fractions.size() - 1;
    }
  } // namespace

  std::string
  GrainMap::model_name(const Model model)
  {
    switch (model)
      {
        case Model::cells:
          return "cells";
        case Model::voronoi:
          return "voronoi";
        case Model::mesh:
          return "mesh";
      }
    return "";
  }

  void
  GrainMap::Parameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Grains");
    prm.declare_entry(
      "Grain model",
      "cells",
      dealii::Patterns::Selection("cells|voronoi|mesh"),
      "Where the grains come from. `cells': every mesh cell is a grain (the "
      "paper's model). `voronoi': a Voronoi tessellation of the specimen; a "
      "cell belongs to the grain of the seed nearest its centre, and the "
      "cells of a grain share their nodes (the displacement is continuous "
      "inside a grain). `mesh': a grain is a material id of the mesh (a Gmsh "
      "physical volume). Interfaces lie only between grains.");
    prm.declare_entry("Number of grains",
                      "0",
                      dealii::Patterns::Integer(0),
                      "voronoi: the number of grains (seeds inside the "
                      "specimen); 0 to set Mean grain size instead.");
    prm.declare_entry(
      "Mean grain size",
      "0",
      dealii::Patterns::Double(0),
      "voronoi: the mean grain size d (m), the diameter of the sphere of the "
      "mean grain volume: the specimen of volume V gets V / (pi d^3 / 6) "
      "grains. 0 to set Number of grains instead.");
    prm.declare_entry(
      "Regularity",
      "0",
      dealii::Patterns::Double(0, 0.65),
      "voronoi: the least distance between two seeds as a fraction of the "
      "mean grain size (dimensionless, 0 to 0.65). 0 gives a Poisson-Voronoi "
      "structure (grain volumes vary by about 42 %); larger values give "
      "rounder grains of more even size.");
    prm.declare_entry(
      "Grain boundaries",
      "planes",
      dealii::Patterns::Selection("planes|cell faces"),
      "Used with Grain model = voronoi only. A Voronoi grain boundary is a "
      "staircase of cell faces. `planes': the interface law sees it as the "
      "Voronoi plane it stands for, which bisects the two seeds: every face "
      "of the boundary splits its jump into opening and slip along the "
      "plane's normal and carries its own area projected on the plane, so "
      "that the boundary has the stiffness, strength and fracture energy per "
      "unit area of the plane and its steps do not interlock (the interface "
      "stiffness's h_e still uses the face's own area). `cell faces': each "
      "face by its own normal and area, as with one-cell grains.");
    prm.declare_entry(
      "Intragranular cracks",
      "false",
      dealii::Patterns::Bool(),
      "Used with Grain model = voronoi or mesh. false: a grain is one "
      "continuous body (its cells share their nodes) that only its "
      "boundaries can crack. true: the grains can break through "
      "(transgranular cracks): every face between two cells of a grain is "
      "a cohesive interface too, by its own normal and area, of the type "
      "Interfaces/Intragranular interface types gives the grain's phase; "
      "the grain then has the interface compliance inside it that one-cell "
      "grains have (with the default Interfaces/Normal stiffness factor 20, "
      "1/20 of a cell's compliance per face crossed), and its cracks follow "
      "its cell faces.");
    prm.declare_entry(
      "Modulus homogeneity index",
      "0",
      dealii::Patterns::Double(0),
      "Heterogeneous stiffness: the Weibull shape m (dimensionless, at "
      "least 0.1) of a factor on each grain's moduli (E, hence both Lame "
      "parameters), drawn per grain with mean 1 from its id and Modulus "
      "seed, the same on any number of ranks, and at least 0.01. The "
      "interfaces' stiffness follows the moduli of their two grains. 0: "
      "every grain has its material's moduli.");
    prm.declare_entry("Modulus seed",
                      "1",
                      dealii::Patterns::Integer(0),
                      "Seed of the modulus factors (dimensionless integer).");
    prm.declare_entry("Voronoi seed",
                      "1",
                      dealii::Patterns::Integer(0),
                      "voronoi: seed of the random seeds' positions "
                      "(dimensionless integer); the grains are the same on "
                      "any number of ranks.");
    prm.declare_entry(
      "Phase volume fractions",
      "",
      dealii::Patterns::Anything(),
      "The volume fraction of each mineral phase (dimensionless, summing to "
      "1), separated by commas: `0.35, 0.60, 0.05' makes phases 0, 1 and 2. "
      "Each grain draws its phase, so that each phase holds its fraction to "
      "within about a grain (with Grain model = cells, each cell draws its "
      "phase independently: the fractions hold on average). The phase is "
      "the grain's material id, so "
      "the Grains entries (one value per material id) give each phase its "
      "properties and Interfaces/Interface types gives each pair of phases "
      "its interface type. Empty: cells keep the material ids of the mesh.");
    prm.declare_entry("Phase seed",
                      "1",
                      dealii::Patterns::Integer(0),
                      "Seed of the phase draw (dimensionless integer).");
    prm.leave_subsection();
  }

  void
  GrainMap::Parameters::parse_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Grains");
    const std::string name    = prm.get("Grain model");
    model                     = name == "voronoi" ? Model::voronoi
                                : name == "mesh"  ? Model::mesh
                                                  : Model::cells;
    number_of_grains          = prm.get_integer("Number of grains");
    mean_grain_size           = prm.get_double("Mean grain size");
    regularity                = prm.get_double("Regularity");
    voronoi_seed              = prm.get_integer("Voronoi seed");
    planar_boundaries         = prm.get("Grain boundaries") == "planes";
    intragranular_cracks      = prm.get_bool("Intragranular cracks");
    modulus_homogeneity_index = prm.get_double("Modulus homogeneity index");
    modulus_seed              = prm.get_integer("Modulus seed");
    require(modulus_homogeneity_index == 0 || modulus_homogeneity_index >= 0.1,
            "Grains/Modulus homogeneity index = " +
              to_text(modulus_homogeneity_index) +
              ": give 0 (homogeneous) or a Weibull shape of at least 0.1 "
              "(below, almost every factor would be the floor of 0.01).");
    phase_seed                       = prm.get_integer("Phase seed");
    const std::string fractions_text = prm.get("Phase volume fractions");
    prm.leave_subsection();

    if (model == Model::voronoi)
      require((number_of_grains > 0) != (mean_grain_size > 0),
              "Grains/Grain model = voronoi needs exactly one of Number of "
              "grains and Mean grain size (m) to be positive; got " +
                std::to_string(number_of_grains) + " and " +
                to_text(mean_grain_size) + ".");

    phase_fractions.clear();
    for (const auto &entry :
         dealii::Utilities::split_string_list(fractions_text))
      {
        double value = 0;
        try
          {
            std::size_t used = 0;
            value            = std::stod(entry, &used);
            require(used == entry.size(), "");
          }
        catch (...)
          {
            throw InputError("Grains/Phase volume fractions: `" + entry +
                             "' is not a number.");
          }
        require(value >= 0 && value <= 1,
                "Grains/Phase volume fractions: " + entry +
                  " is not between 0 and 1.");
        phase_fractions.push_back(value);
      }
    if (!phase_fractions.empty())
      {
        const double total =
          std::accumulate(phase_fractions.begin(), phase_fractions.end(), 0.);
        require(std::abs(total - 1) < 1e-6,
                "Grains/Phase volume fractions add up to " + to_text(total) +
                  ", not 1.");
      }
  }

  void
  GrainMap::reinit(const Parameters &parameters, Mesh &mesh)
  {
    const MPI_Comm communicator = mesh.get_communicator();
    grain_model                 = parameters.model;
    breakable_grains            = parameters.intragranular_cracks;
    modulus_shape               = parameters.modulus_homogeneity_index;
    modulus_seed                = parameters.modulus_seed;
    grain_of_active_cell.clear();
    seed_points.clear();
    figures = Statistics();

    // The specimen: volume (summed exactly) and bounding box.
    ExactSum         local_volume;
    dealii::Point<3> low, high;
    for (unsigned int c = 0; c < 3; ++c)
      {
        low[c]  = std::numeric_limits<double>::max();
        high[c] = -std::numeric_limits<double>::max();
      }
    for (const auto &cell : mesh.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          local_volume.add(cell->measure());
          for (const unsigned int v : cell->vertex_indices())
            for (unsigned int c = 0; c < 3; ++c)
              {
                low[c]  = std::min(low[c], cell->vertex(v)[c]);
                high[c] = std::max(high[c], cell->vertex(v)[c]);
              }
        }
    for (unsigned int c = 0; c < 3; ++c)
      {
        low[c]  = dealii::Utilities::MPI::min(low[c], communicator);
        high[c] = dealii::Utilities::MPI::max(high[c], communicator);
      }
    const double specimen_volume = sum_over_ranks(local_volume, communicator);
    figures.specimen_volume      = specimen_volume;

    if (parameters.model == Model::cells)
      {
        // Each cell a grain: figures and phases cell by cell.
        const auto           &fractions = parameters.phase_fractions;
        std::vector<ExactSum> sums(3 + fractions.size());
        for (const auto &cell : mesh.active_cell_iterators())
          if (!cell->is_artificial())
            {
              if (!fractions.empty())
                cell->set_material_id(
                  phase_at(fractions,
                           uniform_from_key(parameters.phase_seed,
                                            partition_independent_key(cell))));
              if (!cell->is_locally_owned())
                continue;
              const double volume = cell->measure();
              sums[0].add(equivalent_diameter(volume));
              sums[1].add(volume * volume);
              if (!fractions.empty())
                sums[3 + cell->material_id()].add(volume);
            }
        const auto   totals              = sums_over_ranks(sums, communicator);
        const double n                   = mesh.n_global_active_cells();
        figures.n_grains                 = mesh.n_global_active_cells();
        const double mean                = specimen_volume / n;
        figures.mean_grain_size          = equivalent_diameter(mean);
        figures.mean_equivalent_diameter = totals[0] / n;
        figures.volume_variation =
          std::sqrt(std::max(0., totals[1] / n - mean * mean)) / mean;
        for (unsigned int p = 0; p < fractions.size(); ++p)
          figures.phase_volume_fractions.push_back(totals[3 + p] /
                                                   specimen_volume);
        return;
      }

    // The grain of every owned and ghost cell, as an id, and the list of
    // the grains (their ids in increasing order).
    grain_of_active_cell.assign(mesh.n_active_cells(), no_grain);
    std::vector<std::uint64_t> grain_ids;
    if (parameters.model == Model::voronoi)
      {
        // As a double first: a tiny Mean grain size must not wrap around.
        const double wanted =
          parameters.number_of_grains > 0
            ? double(parameters.number_of_grains)
            : std::max(1.,
                       std::round(specimen_volume /
                                  (M_PI / 6. *
                                   std::pow(parameters.mean_grain_size, 3))));
        require(wanted <= mesh.n_global_active_cells(),
                "Grains: " + to_text(wanted) +
                  " Voronoi grains need at least as many cells, and the mesh "
                  "has " +
                  std::to_string(mesh.n_global_active_cells()) +
                  "; raise Geometry/Global refinements or lower the number "
                  "of grains (a grain needs about 30 cells or more to have "
                  "a shape).");
        const unsigned int n_seeds = static_cast<unsigned int>(wanted);
        const double size = equivalent_diameter(specimen_volume / n_seeds);
        VoronoiSeeds seeds;
        seeds.generate(n_seeds,
                       dealii::BoundingBox<3>(std::make_pair(low, high)),
                       specimen_volume,
                       parameters.regularity * size,
                       parameters.voronoi_seed,
                       OwnedCellLocator(mesh));
        for (const auto &cell : mesh.active_cell_iterators())
          if (!cell->is_artificial())
            grain_of_active_cell[cell->active_cell_index()] =
              seeds.nearest(cell->center());
        grain_ids.resize(n_seeds);
        std::iota(grain_ids.begin(), grain_ids.end(), 0);
        if (parameters.planar_boundaries)
          seed_points = seeds.points();
      }
    else
      {
        std::vector<unsigned int> local_ids;
        for (const auto &cell : mesh.active_cell_iterators())
          if (!cell->is_artificial())
            {
              grain_of_active_cell[cell->active_cell_index()] =
                cell->material_id();
              if (cell->is_locally_owned())
                local_ids.push_back(cell->material_id());
            }
        std::sort(local_ids.begin(), local_ids.end());
        local_ids.erase(std::unique(local_ids.begin(), local_ids.end()),
                        local_ids.end());
        const auto ids =
          dealii::Utilities::MPI::compute_set_union(local_ids, communicator);
        grain_ids.assign(ids.begin(), ids.end());
      }

    // Grain volumes in a fixed-point unit, so that their sums over cells
    // and ranks are exact integers: the same on any partition.
    const double volume_unit =
      std::max((high - low)[0] * (high - low)[1] * (high - low)[2],
               specimen_volume) /
      std::pow(2., 60);
    std::vector<long long> grain_volumes(grain_ids.size(), 0);
    const auto             index_of = [&](const std::uint64_t id) {
      return std::lower_bound(grain_ids.begin(), grain_ids.end(), id) -
             grain_ids.begin();
    };
    for (const auto &cell : mesh.active_cell_iterators())
      if (cell->is_locally_owned())
        grain_volumes[index_of(
          grain_of_active_cell[cell->active_cell_index()])] +=
          std::llround(cell->measure() / volume_unit);
    MPI_Allreduce(MPI_IN_PLACE,
                  grain_volumes.data(),
                  grain_volumes.size(),
                  MPI_LONG_LONG,
                  MPI_SUM,
                  communicator);

    double sum_diameters = 0, sum_squares = 0;
    for (const long long fixed : grain_volumes)
      if (fixed > 0)
        {
          const double volume = fixed * volume_unit;
          ++figures.n_grains;
          sum_diameters += equivalent_diameter(volume);
          sum_squares += volume * volume;
        }
    const double n                   = figures.n_grains;
    const double mean                = specimen_volume / n;
    figures.mean_grain_size          = equivalent_diameter(mean);
    figures.mean_equivalent_diameter = sum_diameters / n;
    figures.volume_variation =
      std::sqrt(std::max(0., sum_squares / n - mean * mean)) / mean;

    if (!parameters.phase_fractions.empty())
      assign_phases(parameters, mesh, grain_ids, grain_volumes);
  }

  dealii::Tensor<1, 3>
  GrainMap::boundary_plane_normal(const std::uint64_t from,
                                  const std::uint64_t to) const
  {
    Assert(from < seed_points.size() && to < seed_points.size() && from != to,
           dealii::ExcInternalError());
    const dealii::Tensor<1, 3> direction = seed_points[to] - seed_points[from];
    return direction / direction.norm();
  }

  void
  GrainMap::assign_phases(const Parameters                 &parameters,
                          Mesh                             &mesh,
                          const std::vector<std::uint64_t> &grain_ids,
                          const std::vector<long long>     &grain_volumes)
  {
    // The grains in a random order (a hash of their ids), then phase after
    // phase, each taking grains until it holds its volume fraction: the
    // fractions come out to within a grain, not only on average.
    std::vector<std::pair<std::uint64_t, std::size_t>> order;
    for (std::size_t g = 0; g < grain_ids.size(); ++g)
      order.emplace_back(mix_bits(grain_ids[g] +
                                  golden_gamma * (parameters.phase_seed + 1)),
                         g);
    std::sort(order.begin(), order.end());
    const auto     &fractions = parameters.phase_fractions;
    const long long total =
      std::accumulate(grain_volumes.begin(), grain_volumes.end(), 0LL);
    std::vector<unsigned int> phase_of_grain(grain_ids.size(), 0);
    std::vector<long long>    phase_volume(fractions.size(), 0);
    long long                 before = 0;
    for (const auto &[hash, g] : order)
      {
        // The grain's midpoint in the running volume picks its phase.
        const double middle =
          (before + 0.5 * grain_volumes[g]) / double(std::max(total, 1LL));
        phase_of_grain[g] = phase_at(fractions, middle);
        phase_volume[phase_of_grain[g]] += grain_volumes[g];
        before += grain_volumes[g];
      }
    for (const auto &cell : mesh.active_cell_iterators())
      if (!cell->is_artificial())
        {
          const std::uint64_t id =
            grain_of_active_cell[cell->active_cell_index()];
          cell->set_material_id(
            phase_of_grain[std::lower_bound(
                             grain_ids.begin(), grain_ids.end(), id) -
                           grain_ids.begin()]);
        }
    for (const long long volume : phase_volume)
      figures.phase_volume_fractions.push_back(double(volume) /
                                               double(std::max(total, 1LL)));
  }

  double
  GrainMap::modulus_factor_of_grain(const std::uint64_t grain) const
  {
    if (modulus_shape <= 0)
      return 1.;
    // A stream of its own: the grain's id is mixed with a tag, so that the
    // factors do not correlate with the phases or Weibull strengths drawn
    // from the same seed.
    const double uniform =
      uniform_from_key(modulus_seed, mix_bits(grain ^ 0x6d6f64756c75734bULL));
    const double mean_one = 1. / std::tgamma(1 + 1 / modulus_shape);
    return std::max(0.01,
                    mean_one *
                      std::pow(-std::log1p(-uniform), 1 / modulus_shape));
  }
} // namespace GrainFrac
