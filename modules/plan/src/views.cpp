#include "ropecage/plan/views.hpp"

namespace ropecage::plan {

core::Registry<ViewsFrontEnd>& viewsFrontEnds() {
  static core::Registry<ViewsFrontEnd> r("views_front_end", {{"reconstruct", "ropecage_views_frontend.so"}});
  return r;
}

ReconstructedViews reconstructViews(const ViewsInput& input) {
  return viewsFrontEnds().create("reconstruct")->reconstruct(input);
}

}  // namespace ropecage::plan
