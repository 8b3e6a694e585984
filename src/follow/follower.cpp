// The four followers. Forces that should move the body without deforming it are spread over the
// nodes in proportion to mass (F_i = m_i / M · F): every node gets the same acceleration, so the
// follower itself never stretches a spring. Only the original report's attractor pulls each node
// toward the attractor point, as that report describes (and with the implosion it reports).

#include "follow/follower.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace softplan {
namespace {

// Spreads a total force over the nodes by mass.
void add_uniform(const BodyView& body, const Vec3& total, std::span<Vec3> forces) {
  if (!(body.total_mass > 0.0)) return;
  for (std::size_t i = 0; i < forces.size(); ++i)
    forces[i] += total * (body.masses[i] / body.total_mass);
}

// Geometry of the body against one segment.
struct SegmentFrame {
  Vec3 dir;           // unit, from -> to (zero for a degenerate segment)
  double length = 0;  // m
  double along = 0;   // m, centroid's coordinate along dir from `from`
  Vec3 off_line;      // m, centroid minus its projection on the segment's line
};

SegmentFrame frame(const PathSegment& segment, const Vec3& centroid) {
  SegmentFrame f;
  const Vec3 d = segment.to - segment.from;
  f.length = norm(d);
  f.dir = normalized(d);
  f.along = dot(centroid - segment.from, f.dir);
  f.off_line = centroid - (segment.from + f.along * f.dir);
  return f;
}

// Shared arrival rule of the force followers: within the activation radius of `to`, or past it.
bool arrived(const PathSegment& segment, const BodyView& body, double radius) {
  const SegmentFrame f = frame(segment, body.centroid);
  return norm(body.centroid - segment.to) <= radius || f.along >= f.length;
}

// The constraint's pull back toward the segment's line: a critically damped spring on the
// centroid's offset, k = constraint_stiffness (N/m per kg), damping 2√k.
Vec3 line_pull(const FollowerSettings& s, const SegmentFrame& f, const BodyView& body) {
  const double k = s.constraint_stiffness;
  const Vec3 v_perp = body.centroid_velocity - dot(body.centroid_velocity, f.dir) * f.dir;
  return -body.total_mass * (k * f.off_line + 2.0 * std::sqrt(k) * v_perp);
}

// What every follower keeps: its settings and its kind (a registry id); the force followers
// also the current segment (SegmentFollower).
template <FollowerKind Kind>
class FollowerPart : public Follower {
 public:
  explicit FollowerPart(const FollowerSettings& s) : settings_(s) {}
  [[nodiscard]] FollowerKind kind() const override { return Kind; }

 protected:
  FollowerSettings settings_;
};

// A follower that only pushes: it remembers the segment and drives nothing.
template <FollowerKind Kind>
class SegmentFollower : public FollowerPart<Kind> {
 public:
  using FollowerPart<Kind>::FollowerPart;
  void begin_segment(Simulator& /*sim*/, const PathSegment& segment) override {
    segment_ = segment;
  }
  void end_segment(Simulator& /*sim*/) override {}

 protected:
  PathSegment segment_;
};

class DragFollower final : public FollowerPart<FollowerKind::kDrag> {
 public:
  using FollowerPart::FollowerPart;

  // The driven node is the one leading along the segment; its target runs from where it is to
  // `to` plus the node's offset from the centroid, so that the centroid ends near `to`.
  void begin_segment(Simulator& sim, const PathSegment& segment) override {
    const SoftBodyModel& model = sim.model();
    const std::span<const Vec3> x = sim.positions();
    const Vec3 c = mass_centroid(model, x);
    const Vec3 dir = normalized(segment.to - segment.from);
    node_ = 0;
    double best = -1e300;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double lead = dot(x[i] - c, dir);
      if (lead > best) {
        best = lead;
        node_ = static_cast<std::int32_t>(i);
      }
    }
    start_ = x[static_cast<std::size_t>(node_)];
    // The node's offset from the centroid at *rest* (along its current direction): a body that
    // is stretched behind the node now relaxes on arrival, and its centroid then sits at `to`.
    const std::span<const Vec3> rest = model.rest_positions;
    const double rest_offset =
        norm(rest[static_cast<std::size_t>(node_)] - mass_centroid(model, rest));
    end_ = segment.to + normalized(start_ - c) * rest_offset;
    travelled_ = 0.0;
  }

  void compute(Simulator& sim, const BodyView& /*body*/, double dt,
               std::span<Vec3> /*forces*/) override {
    const double length = norm(end_ - start_);
    const Vec3 dir = normalized(end_ - start_);
    // The target is where the node is at the start of this step; it moves on at the set speed
    // during the step unless it has arrived.
    const bool moving = travelled_ < length;
    const double step = moving ? std::min(settings_.speed * dt, length - travelled_) : 0.0;
    sim.drive_node(node_, start_ + travelled_ * dir, dt > 0.0 ? (step / dt) * dir : Vec3{});
    travelled_ += step;
  }

  [[nodiscard]] bool segment_done(const BodyView& /*body*/) const override {
    return travelled_ >= norm(end_ - start_);
  }

  void end_segment(Simulator& sim) override { sim.release_driven_node(); }

 private:
  std::int32_t node_ = 0;
  Vec3 start_;
  Vec3 end_;
  double travelled_ = 0.0;
};

class SoftConstraintFollower final : public SegmentFollower<FollowerKind::kSoftConstraint> {
 public:
  using SegmentFollower::SegmentFollower;

  // Along the segment: track the set speed (slowing to stop at the goal), the push saturating at
  // `force` N when the body stands still. Across: line_pull().
  void compute(Simulator& /*sim*/, const BodyView& body, double /*dt*/,
               std::span<Vec3> forces) override {
    const SegmentFrame f = frame(segment_, body.centroid);
    const double remaining = f.length - f.along;
    double v_des = settings_.speed;
    if (segment_.is_last) {
      const double k = settings_.constraint_stiffness;
      v_des = std::clamp(std::sqrt(k) * remaining, -settings_.speed, settings_.speed);
    }
    const double v_along = dot(body.centroid_velocity, f.dir);
    const double push = std::clamp(settings_.force * (v_des - v_along) / settings_.speed,
                                   -settings_.force, settings_.force);
    add_uniform(body, push * f.dir + line_pull(settings_, f, body), forces);
  }

  [[nodiscard]] bool segment_done(const BodyView& body) const override {
    return arrived(segment_, body, settings_.activation_radius);
  }
};

class AttractorFollower final : public SegmentFollower<FollowerKind::kAttractor> {
 public:
  using SegmentFollower::SegmentFollower;

  // The original report's attractor: a fixed force of `force` N in total, each node pulled
  // toward the attractor point (so a body that encloses the attractor is squeezed toward it).
  void compute(Simulator& /*sim*/, const BodyView& body, double /*dt*/,
               std::span<Vec3> forces) override {
    if (!(body.total_mass > 0.0)) return;
    for (std::size_t i = 0; i < forces.size(); ++i)
      forces[i] += normalized(segment_.to - body.positions[i]) *
                   (settings_.force * body.masses[i] / body.total_mass);
  }

  // The next attractor activates within the activation radius (no "passed it" rule: the original
  // report's attractors are points, not segments).
  [[nodiscard]] bool segment_done(const BodyView& body) const override {
    return norm(body.centroid - segment_.to) <= settings_.activation_radius;
  }
};

// The original report's proposal: attraction toward the next milestone plus the constraint's
// pull back to the segment; the attraction is a PI speed controller — it weakens as the body
// moves at the set speed (and near the goal) and grows, up to kMaxBoost × force, while the body
// is held back (pushing it through a squeeze).
class HybridFollower final : public SegmentFollower<FollowerKind::kHybrid> {
 public:
  static constexpr double kMaxBoost = 4.0;
  static constexpr double kIntegralTime = 0.5;  // s

  using SegmentFollower::SegmentFollower;

  void compute(Simulator& /*sim*/, const BodyView& body, double dt,
               std::span<Vec3> forces) override {
    const SegmentFrame f = frame(segment_, body.centroid);
    const Vec3 to_target = segment_.to - body.centroid;
    const double distance = norm(to_target);
    const Vec3 toward = normalized(to_target);
    double v_des = settings_.speed;
    // Slow down into the goal: full speed beyond 4 activation radii.
    if (segment_.is_last) v_des *= std::min(1.0, distance / (4.0 * settings_.activation_radius));
    const double v_toward = dot(body.centroid_velocity, toward);
    const double error = (v_des - v_toward) / settings_.speed;
    integral_ = std::clamp(integral_ + error * dt / kIntegralTime, 0.0, kMaxBoost);
    const double gain = std::clamp(error + integral_, 0.0, kMaxBoost);
    const Vec3 attraction = toward * (settings_.force * gain);
    add_uniform(body, attraction + line_pull(settings_, f, body), forces);
  }

  [[nodiscard]] bool segment_done(const BodyView& body) const override {
    return arrived(segment_, body, settings_.activation_radius);
  }

 private:
  double integral_ = 0.0;
};

template <class F>
std::unique_ptr<Follower> make(const FollowerSettings& settings) {
  return std::make_unique<F>(settings);
}

// Registration: one line per follower, in kFollowerKindNames' order (tests/follow checks both).
constexpr FollowerEntry kBuiltinFollowers[] = {
    {"drag", FollowerKind::kDrag, {.drives_node = true}, &make<DragFollower>},
    {"soft_constraint", FollowerKind::kSoftConstraint, {}, &make<SoftConstraintFollower>},
    {"attractor", FollowerKind::kAttractor, {.pulls_each_node = true}, &make<AttractorFollower>},
    {"hybrid", FollowerKind::kHybrid, {}, &make<HybridFollower>},
};

}  // namespace

std::span<const FollowerEntry> builtin_followers() { return kBuiltinFollowers; }

const FollowerEntry& builtin_follower(FollowerKind id) {
  for (const FollowerEntry& e : kBuiltinFollowers)
    if (e.id == id) return e;
  return kBuiltinFollowers[std::size(kBuiltinFollowers) - 1];  // hybrid, the default
}

std::unique_ptr<Follower> make_follower(const FollowerSettings& settings) {
  return builtin_follower(settings.kind).make(settings);
}

}  // namespace softplan
