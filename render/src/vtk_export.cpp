// The run as VTK XML files (vtk_export.hpp).

#include "softplan/render/vtk_export.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>

#include "scene_geometry.hpp"

namespace softplan::render {
namespace {

// The shortest text that reads back as `value` (std::to_chars without a precision).
template <typename T>
void append_number(std::string& out, T value) {
  char buffer[32];
  const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, r.ptr);
}

// A DataArray of `values`, ten to a line (the ASCII format allows any whitespace). Field data
// arrays must say their tuple count (`tuples`; VTK's reader drops them otherwise), others need not.
template <typename T>
void append_array(std::string& out, const char* type, const char* name, int components,
                  std::span<const T> values, std::size_t tuples = 0) {
  out += "        <DataArray type=\"";
  out += type;
  out += '"';
  if (name != nullptr) {
    out += " Name=\"";
    out += name;
    out += '"';
  }
  if (components > 1) out += " NumberOfComponents=\"" + std::to_string(components) + "\"";
  if (tuples > 0) out += " NumberOfTuples=\"" + std::to_string(tuples) + "\"";
  out += " format=\"ascii\">\n";
  for (std::size_t i = 0; i < values.size(); ++i) {
    out += i % 10 == 0 ? "          " : " ";
    append_number(out, values[i]);
    if (i % 10 == 9 || i + 1 == values.size()) out += '\n';
  }
  out += "        </DataArray>\n";
}

std::vector<float> flat_floats(std::span<const Vec3> points) {
  std::vector<float> out;
  out.reserve(points.size() * 3);
  for (const Vec3& p : points) {
    out.push_back(static_cast<float>(p.x));
    out.push_back(static_cast<float>(p.y));
    out.push_back(static_cast<float>(p.z));
  }
  return out;
}

// Triangles 0..count-1 as VTK polys: the corner list and each triangle's end offset.
void append_triangles(std::string& out, std::span<const std::int32_t> corners) {
  std::vector<std::int32_t> offsets(corners.size() / 3);
  for (std::size_t i = 0; i < offsets.size(); ++i)
    offsets[i] = static_cast<std::int32_t>(3 * (i + 1));
  out += "      <Polys>\n";
  append_array(out, "Int32", "connectivity", 1, corners);
  append_array(out, "Int32", "offsets", 1, std::span<const std::int32_t>(offsets));
  out += "      </Polys>\n";
}

// `field_data`: the data set's FieldData element (VTK's reader looks for it in PolyData, before
// the pieces), or empty.
void open_piece(std::string& out, std::size_t points, std::size_t polys,
                const std::string& field_data = {}) {
  out +=
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
      "  <PolyData>\n" +
      field_data + "    <Piece NumberOfPoints=\"" + std::to_string(points) +
      "\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"" +
      std::to_string(polys) + "\">\n";
}

void close_piece(std::string& out) { out += "    </Piece>\n  </PolyData>\n</VTKFile>\n"; }

void append_points(std::string& out, std::span<const float> xyz) {
  out += "      <Points>\n";
  append_array(out, "Float32", "Points", 3, xyz);
  out += "      </Points>\n";
}

bool finite_float(double v) {
  return std::isfinite(v) && std::abs(v) <= double{std::numeric_limits<float>::max()};
}

// The triangles of obstacle `o` alone, as the renderer builds them.
std::vector<detail::LitVertex> obstacle_triangles(const Scene& alone, const Obstacle& o,
                                                  double world_time) {
  std::vector<detail::LitVertex> tris;
  if (o.motion.moving()) {
    detail::build_moving_triangles(std::span<const Obstacle>(&o, 1), world_time, tris);
    return tris;
  }
  const detail::StaticScene built = detail::build_static_scene(alone);
  tris = built.plane_triangles;
  tris.insert(tris.end(), built.solid_triangles.begin(), built.solid_triangles.end());
  return tris;
}

}  // namespace

Result<std::vector<Vec3>> frame_velocities(const LoggedFrame* before, const LoggedFrame& at,
                                           const LoggedFrame* after) {
  std::vector<Vec3> v(at.positions.size());
  const LoggedFrame* a = before != nullptr ? before : &at;
  const LoggedFrame* b = after != nullptr ? after : &at;
  if (a == b) return v;
  const double dt = b->time - a->time;
  const SourceLocation where{"", 0, 0};
  if (!(dt > 0.0)) {
    return make_error(where, "",
                      "the frames at t = " + std::to_string(a->time) + " s and t = " +
                          std::to_string(b->time) + " s are not in increasing time order");
  }
  for (std::size_t i = 0; i < v.size(); ++i) {
    v[i] = (b->positions[i] - a->positions[i]) / dt;
    if (!finite_float(v[i].x) || !finite_float(v[i].y) || !finite_float(v[i].z)) {
      return make_error(where, "",
                        "the velocity at t = " + std::to_string(at.time) +
                            " s is not finite (a run that went unstable)");
    }
  }
  return v;
}

std::string body_polydata(std::span<const Face> faces, const LoggedFrame& frame,
                          std::span<const Vec3> velocity) {
  std::string out;
  out.reserve(frame.positions.size() * 96 + faces.size() * 24);
  // The simulated time, as ParaView's readers look for it in a file of a series.
  std::string field = "      <FieldData>\n";
  const double time[1] = {frame.time};
  append_array(field, "Float64", "TimeValue", 1, std::span<const double>(time), 1);
  field += "      </FieldData>\n";
  open_piece(out, frame.positions.size(), faces.size(), field);
  out += "      <PointData Scalars=\"strain\" Vectors=\"velocity\">\n";
  std::vector<float> strain(frame.node_strain.begin(), frame.node_strain.end());
  append_array(out, "Float32", "strain", 1, std::span<const float>(strain));
  const std::vector<float> v = flat_floats(velocity);
  append_array(out, "Float32", "velocity", 3, std::span<const float>(v));
  out += "      </PointData>\n";
  const std::vector<float> xyz = flat_floats(frame.positions);
  append_points(out, xyz);
  std::vector<std::int32_t> corners;
  corners.reserve(faces.size() * 3);
  for (const Face& f : faces) corners.insert(corners.end(), f.begin(), f.end());
  append_triangles(out, corners);
  close_piece(out);
  return out;
}

std::string obstacles_polydata(const Scene& scene, double world_time) {
  Scene alone = scene;  // one obstacle at a time, for its index
  alone.obstacles.clear();
  std::vector<Vec3> points;
  std::vector<std::int32_t> owner;
  for (std::size_t i = 0; i < scene.obstacles.size(); ++i) {
    alone.obstacles.assign(1, scene.obstacles[i]);
    for (const detail::LitVertex& v : obstacle_triangles(alone, scene.obstacles[i], world_time))
      points.push_back({v.position[0], v.position[1], v.position[2]});
    owner.resize(points.size() / 3, static_cast<std::int32_t>(i));
  }
  std::vector<std::int32_t> corners(points.size());
  for (std::size_t i = 0; i < corners.size(); ++i) corners[i] = static_cast<std::int32_t>(i);
  std::string out;
  open_piece(out, points.size(), owner.size());
  out += "      <CellData Scalars=\"obstacle\">\n";
  append_array(out, "Int32", "obstacle", 1, std::span<const std::int32_t>(owner));
  out += "      </CellData>\n";
  append_points(out, flat_floats(points));
  append_triangles(out, corners);
  close_piece(out);
  return out;
}

std::string vtk_collection(std::span<const VtkDataSet> datasets) {
  std::string out =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      "  <Collection>\n";
  for (const VtkDataSet& d : datasets) {
    out += "    <DataSet timestep=\"";
    append_number(out, d.time);
    out += "\" group=\"\" part=\"0\" file=\"" + d.file + "\"/>\n";
  }
  out += "  </Collection>\n</VTKFile>\n";
  return out;
}

LoggedFrame soft_obstacle_frame(const LoggedFrame& frame, std::size_t k) {
  LoggedFrame out;
  out.time = frame.time;
  if (k < frame.soft_obstacles.size()) {
    out.positions = frame.soft_obstacles[k].positions;
    out.node_strain = frame.soft_obstacles[k].node_strain;
  }
  return out;
}

std::string soft_obstacle_file(std::size_t k, std::size_t index) {
  char name[48];
  std::snprintf(name, sizeof name, "soft_obstacle_%zu_%05zu.vtp", k, index);
  return name;
}

std::string soft_obstacle_collection_file(std::size_t k) {
  return "soft_obstacle_" + std::to_string(k) + ".pvd";
}

std::string vtk_collection(std::span<const VtkDataSet> datasets, const std::string& comment) {
  std::string text = vtk_collection(datasets);
  if (comment.empty()) return text;
  // A comment may hold anything but "--" (and must not end in '-').
  std::string safe;
  for (const char c : comment) {
    if (c == '-' && !safe.empty() && safe.back() == '-') safe += ' ';
    safe += c;
  }
  const std::size_t after_declaration = text.find('\n') + 1;
  text.insert(after_declaration, "<!-- " + safe + " -->\n");
  return text;
}

std::vector<Diagnostic> check_exportable(const LoggedFrame& frame, const std::string& log_path) {
  const auto finite_state = [](const std::vector<Vec3>& x, const std::vector<double>& s) {
    return std::all_of(x.begin(), x.end(),
                       [](const Vec3& p) {
                         return finite_float(p.x) && finite_float(p.y) && finite_float(p.z);
                       }) &&
           std::all_of(s.begin(), s.end(), finite_float);
  };
  const bool finite =
      finite_float(frame.time) && finite_state(frame.positions, frame.node_strain) &&
      std::all_of(
          frame.soft_obstacles.begin(), frame.soft_obstacles.end(),
          [&](const LoggedBodyState& b) { return finite_state(b.positions, b.node_strain); });
  if (finite) return {};
  return {make_error(SourceLocation{log_path, 0, 0}, "",
                     "the frame at t = " + std::to_string(frame.time) +
                         " s holds positions or strains that are not finite (a run that went "
                         "unstable); VTK files would hold NaN")};
}

}  // namespace softplan::render
