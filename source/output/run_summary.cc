#include <grainfrac/output/run_summary.h>

#include <cstdio>
#include <iomanip>
#include <sstream>

namespace GrainFrac
{
  namespace
  {
    /** @p text as the inside of a JSON string. */
    std::string
    json_escaped(const std::string &text)
    {
      std::string escaped;
      for (const char c : text)
        if (c == '"' || c == '\\')
          escaped += std::string("\\") + c;
        else if (static_cast<unsigned char>(c) < 0x20)
          {
            // Control characters (a newline, a tab in an instance name).
            char code[8];
            std::snprintf(code, sizeof(code), "\\u%04x", unsigned(c));
            escaped += code;
          }
        else
          escaped += c;
      return escaped;
    }
  } // namespace

  std::string
  run_summary_json(const RunSummary &run)
  {
    std::ostringstream json;
    json << std::setprecision(12);
    const auto &structure = run.grain_structure;
    json << "{\n"
         << "  \"cells\": " << run.cells << ",\n"
         << "  \"grains\": " << structure.n_grains << ",\n"
         << "  \"interfaces\": " << run.interfaces << ",\n";
    // Said of extrinsic runs only: the intrinsic summary stays as it was.
    if (run.insertion == "extrinsic")
      json << "  \"insertion\": \"extrinsic\",\n"
           << "  \"tied_faces\": " << run.tied_faces << ",\n"
           << "  \"inserted_interface_time_step_limit\": "
           << run.limits.candidate_interface << ",\n";
    if (run.limits.inserted_eigenvalue_step > 0)
      json << "  \"inserted_eigenvalue_time_step_limit\": "
           << run.limits.inserted_eigenvalue_step << ",\n";
    json << "  \"grain_structure\": {\n"
         << "    \"mean_grain_size\": " << structure.mean_grain_size << ",\n"
         << "    \"mean_equivalent_diameter\": "
         << structure.mean_equivalent_diameter << ",\n"
         << "    \"volume_variation\": " << structure.volume_variation;
    const auto &fractions = structure.phase_volume_fractions;
    for (std::size_t p = 0; p < fractions.size(); ++p)
      json << ",\n    \"phase_" << p << "_volume_fraction\": " << fractions[p];
    json << "\n  },\n"
         << "  \"ranks\": " << run.ranks << ",\n"
         << "  \"steps\": " << run.steps << ",\n"
         << "  \"time_step\": " << run.time_step << ",\n"
         << "  \"end_time\": " << run.end_time << ",\n"
         << "  \"bulk_time_step_limit\": " << run.limits.bulk << ",\n"
         << "  \"interface_time_step_limit\": " << run.limits.interface << ",\n"
         << "  \"eigenvalue_time_step_limit\": " << run.limits.eigenvalue_step
         << ",\n"
         << "  \"wall_time\": " << run.wall_time << ",\n"
         << "  \"ns_per_cell_step\": " << run.ns_per_cell_step << ",\n"
         << "  \"step_ns_per_cell_step\": " << run.step_ns_per_cell_step
         << ",\n"
         << "  \"setup_time\": " << run.setup_time << ",\n"
         << "  \"loop_ns_per_cell_step\": {";
    for (std::size_t i = 0; i < run.loop_phases.size(); ++i)
      json << (i == 0 ? "\n" : ",\n") << "    \""
           << json_escaped(run.loop_phases[i].first)
           << "\": " << run.loop_phases[i].second;
    json << "\n  },\n"
         << "  \"summary\": {";
    for (std::size_t i = 0; i < run.summary.size(); ++i)
      json << (i == 0 ? "\n" : ",\n") << "    \"" << run.summary[i].first
           << "\": " << run.summary[i].second;
    json << "\n  },\n"
         << "  \"warnings\": [";
    for (std::size_t i = 0; i < run.warnings.size(); ++i)
      json << (i == 0 ? "\n" : ",\n") << "    \""
           << json_escaped(run.warnings[i]) << "\"";
    json << (run.warnings.empty() ? "]" : "\n  ]") << "\n}\n";
    return json.str();
  }
} // namespace GrainFrac
