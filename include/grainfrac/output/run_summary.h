#ifndef grainfrac_output_run_summary_h
#define grainfrac_output_run_summary_h

#include <grainfrac/grains/grain_map.h>
#include <grainfrac/time_integration/stable_time_step.h>

#include <string>
#include <utility>
#include <vector>

namespace GrainFrac
{
  /** What summary.json says of a run (doc/user_guide.md lists the keys). */
  struct RunSummary
  {
    unsigned long long   cells      = 0;
    unsigned long long   interfaces = 0;
    std::string          insertion  = "intrinsic"; // Interfaces/Insertion
    unsigned long long   tied_faces = 0; // extrinsic: faces not inserted
    GrainMap::Statistics grain_structure;
    unsigned int         ranks     = 1;
    unsigned int         steps     = 0;
    double               time_step = 0; // s
    double               end_time  = 0; // s
    TimeStepLimits       limits;
    double               wall_time             = 0; // s
    double               ns_per_cell_step      = 0; // the loop, output included
    double               step_ns_per_cell_step = 0; // the step alone
    double               setup_time            = 0; // s
    /**
     * ns_per_cell_step phase by phase (the step, the checks, the history
     * rows, each postprocessor, ...), the slowest rank's time of each.
     */
    std::vector<std::pair<std::string, double>> loop_phases;
    /** One value of every history column (SummaryValues). */
    std::vector<std::pair<std::string, double>> summary;
    /** The sentences the run printed as warnings. */
    std::vector<std::string> warnings;
  };

  /** summary.json's text for @p run. */
  std::string
  run_summary_json(const RunSummary &run);
} // namespace GrainFrac

#endif
