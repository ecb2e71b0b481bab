#include <deal.II/base/utilities.h>

#include <grainfrac/checkpoint/saved_state.h>
#include <grainfrac/core/error.h>
#include <grainfrac/output/xdmf_series.h>

#include "../core/parallel_hdf5.h"

#include <cstdio>
#include <fstream>
#include <sstream>

namespace GrainFrac
{
  namespace
  {
    /** deal.II's lexicographic patch vertices in XDMF (VTK) order. */
    template <int dim>
    constexpr std::array<unsigned int, 1 << dim>
    xdmf_vertex_order();

    template <>
    constexpr std::array<unsigned int, 4>
    xdmf_vertex_order<2>()
    {
      return {{0, 1, 3, 2}};
    }

    template <>
    constexpr std::array<unsigned int, 8>
    xdmf_vertex_order<3>()
    {
      return {{0, 1, 3, 2, 4, 5, 7, 6}};
    }

    std::string
    data_item(const std::string &file,
              const std::string &dataset,
              const std::string &dimensions,
              const char        *number_type)
    {
      return "<DataItem Dimensions=\"" + dimensions + "\" NumberType=\"" +
             number_type + "\" Precision=\"4\" Format=\"HDF\">" + file + ":/" +
             dataset + "</DataItem>";
    }
  } // namespace

  XdmfSeries::XdmfSeries(const std::string &directory,
                         const std::string &stem,
                         MPI_Comm           communicator)
      : directory(directory)
      , stem(stem)
      , communicator(communicator)
  {
  }

  template <int dim>
  void
  XdmfSeries::write(
    const std::vector<dealii::DataOutBase::Patch<dim, 3>> &patches,
    const std::vector<std::string>                        &component_names,
    const VectorRanges                                    &vectors,
    const double                                           time)
  {
    constexpr unsigned int vertices     = 1u << dim;
    constexpr auto         order        = xdmf_vertex_order<dim>();
    const unsigned int     n_components = component_names.size();

    const auto [first_cell, n_cells] =
      HDF5Calls::offset_and_total(patches.size(), communicator);
    if (n_cells == 0)
      return;
    const unsigned long long n_nodes     = n_cells * vertices;
    const unsigned long long local_nodes = patches.size() * vertices;

    std::vector<float>         nodes;
    std::vector<std::uint32_t> cells;
    require(n_nodes < (1ull << 32),
            "Output: more than 2^32 vertices in one HDF5 output.");
    nodes.reserve(3 * local_nodes);
    cells.reserve(local_nodes);
    for (std::size_t p = 0; p < patches.size(); ++p)
      {
        require(patches[p].n_subdivisions == 1,
                "Output: the HDF5 writer takes patches without subdivisions.");
        for (unsigned int v = 0; v < vertices; ++v)
          {
            for (unsigned int c = 0; c < 3; ++c)
              nodes.push_back(patches[p].vertices[order[v]][c]);
            cells.push_back((first_cell + p) * vertices + v);
          }
      }

    const std::string index =
      dealii::Utilities::int_to_string(records.size(), 5);
    const std::string h5_name   = stem + "_" + index + ".h5";
    const std::string file_name = directory + "/" + h5_name;

    HDF5Calls::silence_error_stack();
    const hid_t access = HDF5Calls::parallel_access(communicator);
    const hid_t file =
      H5Fcreate(file_name.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access);
    H5Pclose(access);
    HDF5Calls::checked(file, "create the file", file_name);
    const unsigned long long first_node = first_cell * vertices;
    HDF5Calls::write_rows(file,
                          "/nodes",
                          H5T_NATIVE_FLOAT,
                          nodes.data(),
                          first_node,
                          local_nodes,
                          n_nodes,
                          3,
                          file_name);
    HDF5Calls::write_rows(file,
                          "/cells",
                          H5T_NATIVE_UINT32,
                          cells.data(),
                          first_cell,
                          patches.size(),
                          n_cells,
                          vertices,
                          file_name);

    std::ostringstream grid;
    grid << "<Grid Name=\"" << stem << "\" GridType=\"Uniform\">\n"
         << "  <Time Value=\"" << exact_text(time) << "\"/>\n"
         << "  <Geometry GeometryType=\"XYZ\">\n    "
         << data_item(h5_name, "nodes", std::to_string(n_nodes) + " 3", "Float")
         << "\n  </Geometry>\n"
         << "  <Topology TopologyType=\""
         << (dim == 3 ? "Hexahedron" : "Quadrilateral")
         << "\" NumberOfElements=\"" << n_cells << "\">\n    "
         << data_item(h5_name,
                      "cells",
                      std::to_string(n_cells) + " " + std::to_string(vertices),
                      "UInt")
         << "\n  </Topology>\n";

    // One data set per field: the components of a vector range together.
    std::vector<float> values;
    for (unsigned int component = 0; component < n_components;)
      {
        unsigned int width = 1;
        for (const auto &range : vectors)
          if (std::get<0>(range) == component)
            width = std::get<1>(range) - std::get<0>(range) + 1;
        const std::string &name = component_names[component];
        values.clear();
        for (const auto &patch : patches)
          for (unsigned int v = 0; v < vertices; ++v)
            for (unsigned int c = 0; c < width; ++c)
              values.push_back(patch.data(component + c, order[v]));
        HDF5Calls::write_rows(file,
                              "/" + name,
                              H5T_NATIVE_FLOAT,
                              values.data(),
                              first_node,
                              local_nodes,
                              n_nodes,
                              width,
                              file_name);
        grid << "  <Attribute Name=\"" << name << "\" AttributeType=\""
             << (width == 1 ? "Scalar" : "Vector")
             << "\" Center=\"Node\">\n    "
             << data_item(h5_name,
                          name,
                          std::to_string(n_nodes) +
                            (width == 1 ? "" : " " + std::to_string(width)),
                          "Float")
             << "\n  </Attribute>\n";
        component += width;
      }
    HDF5Calls::checked(H5Fclose(file), "close the file", file_name);
    grid << "</Grid>\n";
    records.emplace_back(time, grid.str());

    int rank = 0, written = 1;
    MPI_Comm_rank(communicator, &rank);
    const std::string index_name = directory + "/" + stem + ".xdmf";
    if (rank == 0)
      {
        std::ofstream xdmf(index_name + ".part");
        xdmf << "<?xml version=\"1.0\" ?>\n"
             << "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
             << "<Xdmf Version=\"2.0\">\n<Domain>\n"
             << "<Grid Name=\"" << stem
             << "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
        for (const auto &record : records)
          xdmf << record.second;
        xdmf << "</Grid>\n</Domain>\n</Xdmf>\n";
        xdmf.close();
        written =
          static_cast<bool>(xdmf) &&
          std::rename((index_name + ".part").c_str(), index_name.c_str()) == 0;
      }
    MPI_Bcast(&written, 1, MPI_INT, 0, communicator);
    require(written == 1,
            "Cannot write `" + index_name + "' (is the disk full?).");
  }

  template void
  XdmfSeries::write<2>(const std::vector<dealii::DataOutBase::Patch<2, 3>> &,
                       const std::vector<std::string> &,
                       const VectorRanges &,
                       double);
  template void
  XdmfSeries::write<3>(const std::vector<dealii::DataOutBase::Patch<3, 3>> &,
                       const std::vector<std::string> &,
                       const VectorRanges &,
                       double);
} // namespace GrainFrac
