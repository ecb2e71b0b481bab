#include <grainfrac/core/plugin_base.h>

namespace GrainFrac
{
  void
  PluginBase::parse_parameters(dealii::ParameterHandler &)
  {
  }

  void
  PluginBase::save_state(SavedState &) const
  {
  }

  void
  PluginBase::load_state(const SavedState &)
  {
  }
} // namespace GrainFrac
