// The fix for a leak in PCL 1.13's Poisson (the pcl_poisson back-end,
// modules/reconstruct/src/pcl_poisson.cpp). It lives in the sensing library
// because that is the library that brings libpcl_surface into a process
// (tabletop.cpp uses PCL's surface module), and an interposed definition
// must come before libpcl_surface in the dynamic linker's lookup order.
//
// pcl::poisson::BSplineData::clearDotTables frees the DV and DD dot tables
// only when the VV flag is set. The solver calls setDotTables(DD | DV) after
// clearDotTables(DV) did nothing, so every reconstruction loses one table:
// (2^(depth+1) − 1)² floats, 260 100 bytes at depth 7. For a stage at
// 1 frame/s that is about 0.9 GB an hour. PCL 1.14 fixed clearDotTables
// (PointCloudLibrary/pcl#5832); Debian 12 ships 1.13.
//
// clearDotTables is inlined inside libpcl_surface, but setDotTables is
// called through the PLT, and libpcl_surface is bound at load time
// (BIND_NOW) in the global scope. A process that can use the plugin links
// libropecage_reconstruct (the back-end registry), which needs this library,
// which needs libpcl_surface: breadth-first, libropecage_sensing comes
// first, so its definition is the one the PLT gets (unless an executable
// links libpcl_surface itself ahead of ours: then PCL's leak remains). The
// definition below therefore replaces PCL's setDotTables for the degree
// pcl::Poisson uses (2, the default, which the plugin never changes). It
// frees the tables the flags are about to reallocate, then calls PCL's own
// setDotTables, found with dlsym(RTLD_NEXT). If that lookup failed (a PCL
// without the symbol) the reconstruction throws, so the back-end reports an
// error rather than solving with missing tables.
// Checked by PclPoisson.RepeatedReconstructionsDoNotGrowTheHeap.
#include <dlfcn.h>

#include <stdexcept>

#include <pcl/surface/3rdparty/poisson4/bspline_data.h>

namespace {

using Data = pcl::poisson::BSplineData<2, float>;
using SetDotTables = void (*)(Data*, int);

SetDotTables pclSetDotTables() {
  static const SetDotTables original =
      reinterpret_cast<SetDotTables>(dlsym(RTLD_NEXT, "_ZN3pcl7poisson11BSplineDataILi2EfE12setDotTablesEi"));
  return original;
}

}  // namespace

namespace pcl::poisson {

template <>
void BSplineData<2, float>::setDotTables(int flags) {
  if (flags & DV_DOT_FLAG) {
    delete[] dvDotTable;
    dvDotTable = nullptr;
  }
  if (flags & DD_DOT_FLAG) {
    delete[] ddDotTable;
    ddDotTable = nullptr;
  }
  const SetDotTables original = pclSetDotTables();
  thread_local bool inside = false;  // RTLD_NEXT finding this very function again
  if (!original || inside)
    throw std::runtime_error("pcl_poisson: PCL's BSplineData<2, float>::setDotTables not found after the leak fix");
  struct Inside {  // reset also when PCL throws (std::bad_alloc)
    Inside() { inside = true; }
    ~Inside() { inside = false; }
  } guard;
  original(this, flags);
}

}  // namespace pcl::poisson
