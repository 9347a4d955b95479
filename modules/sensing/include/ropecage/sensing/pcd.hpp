// ropecage/sensing/pcd.hpp — PCD point-cloud files through PCL's
// pcl::PCDReader / pcl::io::savePCDFileBinary (PCL file format v0.7:
// https://pointclouds.org/documentation/tutorials/pcd_file_format.html).
//
// The header and the size of the data are checked before PCL reads the body
// (PCL crashes on some malformed headers and reads non-numeric ASCII values
// as 0). Points are in the sensor frame; VIEWPOINT (tx ty tz qw qx qy qz) is
// the sensor's pose in the world (PCL's convention). Any field layout works
// as long as x, y and z are there; rgb / rgba is kept, other fields (normals,
// the Washington RGB-D dataset's imX imY) are ignored. Organized clouds keep
// their width × height and NaNs. Every failure throws core::InputError
// whose message starts with the path.
#pragma once

#include <string>

#include "ropecage/sensing/view.hpp"

namespace ropecage::sensing {

/// Reads a PCD file (ascii, binary or binary_compressed). Throws on a
/// missing/empty/corrupt file, no x/y/z fields, no points, every point NaN,
/// an infinite coordinate, or a VIEWPOINT that is not a pose (a quaternion of
/// norm ≠ 1 is normalised with a warning; a zero one is an error).
View readPcd(const std::string& path);

/// Writes a view as a binary PCD with its sensor pose as VIEWPOINT (rgb and
/// the organized layout kept).
void writePcd(const std::string& path, const View& view);

}  // namespace ropecage::sensing
