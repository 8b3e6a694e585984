// softplan._softplan: the extension module behind the softplan Python package (docs/python.md).

#include "python/bindings.hpp"
#include "softplan/base/version.hpp"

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

PYBIND11_MODULE(_softplan, m) {
  m.doc() = "softplan: motion planning for physically simulated pressurized soft bodies";
  m.attr("__version__") = std::string(softplan::softplan_version());
  softplan::python::bind_scene(m);
  softplan::python::bind_simulator(m);
  softplan::python::bind_run(m);
}
