#include "python/bindings.hpp"

namespace softplan::python {

py::array_t<double> vec3_array(std::span<const Vec3> values) {
  py::array_t<double> out({static_cast<py::ssize_t>(values.size()), py::ssize_t{3}});
  double* p = out.mutable_data();
  for (const Vec3& v : values) {
    *p++ = v.x;
    *p++ = v.y;
    *p++ = v.z;
  }
  return out;
}

}  // namespace softplan::python
