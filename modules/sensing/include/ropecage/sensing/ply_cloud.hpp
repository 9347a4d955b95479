// ropecage/sensing/ply_cloud.hpp — the vertices of a PLY file as a point
// cloud, through PCL's pcl::PLYReader (faces are ignored), checked before
// PCL reads them (ASCII values must be numbers, binary data long enough).
// PLY has no viewpoint: the view's pose is the identity until a views file
// gives it (frame_yaml.hpp). Points are in the sensor frame.
#pragma once

#include <string>

#include "ropecage/sensing/view.hpp"

namespace ropecage::sensing {

/// Reads the vertices of a PLY file; throws core::InputError naming the
/// file on a missing/empty/corrupt file, no x/y/z, no points, every point
/// NaN or an infinite coordinate.
View readPlyCloud(const std::string& path);

}  // namespace ropecage::sensing
