// Declares the API version but has no registration function.
#include "ropecage/core/plugin.hpp"

ROPECAGE_PLUGIN_EXPORT int ropecage_plugin_api_version() { return ROPECAGE_PLUGIN_API_VERSION; }
