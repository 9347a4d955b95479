// Built "for" the next plugin API version: the loader must refuse it before
// calling its registration function.
#include "shapes.hpp"

ROPECAGE_PLUGIN_EXPORT int ropecage_plugin_api_version() { return ROPECAGE_PLUGIN_API_VERSION + 1; }
ROPECAGE_PLUGIN_EXPORT void ropecage_register_plugin(ropecage::core::PluginRegistrar&) {
  throw std::logic_error("the registration function of a plugin of another API version was called");
}
