// softplan._softplan: the extension module behind the softplan Python package (docs/python.md).

#include "python/bindings.hpp"
#include "softplan/base/version.hpp"

PYBIND11_MODULE(_softplan, m) {
  m.doc() = "softplan: motion planning for physically simulated pressurized soft bodies";
  m.attr("__version__") = std::string(softplan::softplan_version());
  softplan::python::bind_scene(m);
  softplan::python::bind_simulator(m);
  softplan::python::bind_run(m);
  softplan::python::bind_render(m);
}
