#include "ropecage/core/direction.hpp"

#include <map>
#include <sstream>

namespace ropecage::core {

Vec3 parseDirection(const std::string& text, const std::string& what) {
  static const std::map<std::string, Vec3> axes{{"x", Vec3::UnitX()},  {"y", Vec3::UnitY()},  {"z", Vec3::UnitZ()},
                                                {"-x", -Vec3::UnitX()}, {"-y", -Vec3::UnitY()}, {"-z", -Vec3::UnitZ()},
                                                {"+x", Vec3::UnitX()},  {"+y", Vec3::UnitY()},  {"+z", Vec3::UnitZ()}};
  const auto it = axes.find(text);
  if (it != axes.end()) return it->second;
  Vec3 v;
  char c1 = 0, c2 = 0;
  std::istringstream in(text);
  if (in >> v.x() >> c1 >> v.y() >> c2 >> v.z() && c1 == ',' && c2 == ',' && (in >> std::ws).eof() && v.allFinite() &&
      v.norm() > 0)
    return v.normalized();
  throw InputError(what + " must be one of x, y, z, -x, -y, -z or a non-zero vector 'a,b,c' (got '" + text + "')");
}

}  // namespace ropecage::core
