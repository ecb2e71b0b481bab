"""The automatic step is stable; a step forced above the stable limit is
refused before the run starts, and when allowed, the instability is caught
and the run stops with a clear message instead of writing NaN."""

import math
import os

from grainfrac_testing import check, history, parameter_file, run, summary

short = ["Output/Write solution=false", "End time=3e-5"]

# 1. Near the limit (C = 0.9) the run stays bounded: energy balance closes.
_, output = run(parameter_file("default.prm"),
                short + ["Time stepping/Time step scale factor=0.9"])
s = summary(output)
h = history(output)
check(all(math.isfinite(v) for values in h.values() for v in values),
      "history is finite at C = 0.9")
check(max(abs(e) for e in h["energy_balance_error"][len(h["time"]) // 2:]) < 1e-3,
      "energy balance error stays below 1e-3 at C = 0.9 (max %.2e)"
      % max(abs(e) for e in h["energy_balance_error"][len(h["time"]) // 2:]))
check(s["eigenvalue_time_step_limit"] <= s["interface_time_step_limit"] * 1.0001,
      "the eigenvalue limit (%.3e s) is not above the interface spring "
      "estimate (%.3e s)" % (s["eigenvalue_time_step_limit"], s["interface_time_step_limit"]))

unstable_step = 1.5 * s["interface_time_step_limit"]

# 2. A fixed step of 1.5 times the interface limit is refused up front.
result, output = run(parameter_file("default.prm"),
                     short + ["Time stepping/Fixed time step=%.6e" % unstable_step],
                     expect_success=False)
check(result.returncode != 0, "a step of 1.5 x the interface limit is refused")
check("Fixed time step" in result.stderr and "exceeds the stable limit" in result.stderr,
      "the message names the parameter: " + result.stderr.strip())
check(not os.path.exists(output), "nothing was written")

# 3. When allowed, the growing solution is detected and the run stops.
result, output = run(parameter_file("default.prm"),
                     short + ["Time stepping/Fixed time step=%.6e" % unstable_step,
                              "Time stepping/Allow unstable time step=true",
                              "Output/Write solution=true",
                              "Output/Solution interval=1e-6"],
                     expect_success=False)
check(result.returncode != 0, "the unstable run ends with a non-zero exit code")
check("became unstable" in result.stderr and
      any(reason in result.stderr for reason in
          ("faster than the P-wave speed", "kinetic energy", "no longer finite")),
      "the instability monitor stopped it and says why: " + result.stderr.strip())
check("Stacktrace" not in result.stderr and "terminate" not in result.stderr,
      "no exception trace")
h = history(output)
check(all(math.isfinite(v) for values in h.values() for v in values),
      "the history written before the stop is finite (%d rows)" % len(h["time"]))
check(not os.path.exists(os.path.join(output, "summary.json")),
      "no summary of a failed run")
