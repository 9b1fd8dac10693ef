// The collision world with FCL: one prism per obstacle in a dynamic AABB
// tree, a sphere for the robot's disc and a capsule for its swept disc (shape
// choices and accuracy: collision_world.hpp). The tree finds the candidates;
// the narrow phase is FCL's closed forms where it has them (a sphere against
// a cylinder or a box) and lcform's own in the plane where FCL would call
// libccd, which allocates (a sphere against a polygon piece, the swept disc
// against anything): no query allocates.
#include "lcform/collision/collision_world.hpp"

#include "lcform/core/polygon.hpp"
#include "lcform/core/shape_distance.hpp"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/halfspace.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/detail/gjk_solver_libccd.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace lcform::collision {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

fcl::Transform3d planar_transform(Vec2 position, double angle) {
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.translation() = fcl::Vector3d(position.x, position.y, 0.0);
  tf.linear() = Eigen::AngleAxisd(angle, fcl::Vector3d::UnitZ()).toRotationMatrix();
  return tf;
}

// A convex polygon (counter-clockwise, about its vertex centroid) as a closed
// prism: bottom face, top face, one quad per edge, all facing outwards.
std::shared_ptr<fcl::Convexd> polygon_prism(const std::vector<Vec2>& v, Vec2 centre, double half_depth) {
  const int n = static_cast<int>(v.size());
  auto vertices = std::make_shared<std::vector<fcl::Vector3d>>();
  for (int k = 0; k < 2; ++k) {
    for (const Vec2& p : v) vertices->emplace_back(p.x - centre.x, p.y - centre.y, k == 0 ? -half_depth : half_depth);
  }
  auto faces = std::make_shared<std::vector<int>>();
  faces->push_back(n);  // bottom, seen from below: clockwise in the plane
  for (int i = n - 1; i >= 0; --i) faces->push_back(i);
  faces->push_back(n);  // top
  for (int i = 0; i < n; ++i) faces->push_back(n + i);
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    faces->insert(faces->end(), {4, i, j, n + j, n + i});
  }
  return std::make_shared<fcl::Convexd>(vertices, n + 2, faces);
}

}  // namespace

namespace {

/// Distance from c to the segment a-b [m].
double segment_point_distance(Vec2 a, Vec2 b, Vec2 c) {
  const Vec2 e = b - a, r = c - a;
  const double length2 = e.x * e.x + e.y * e.y;
  const double u = length2 > 0.0 ? std::clamp((r.x * e.x + r.y * e.y) / length2, 0.0, 1.0) : 0.0;
  return norm(r - u * e);
}

/// Distance between the segments a-b and c-d [m]: 0 where they cross or touch.
double segment_segment_distance(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  auto cross = [](Vec2 u, Vec2 v) { return u.x * v.y - u.y * v.x; };
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  if (((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0)) && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0)))
    return 0.0;  // a proper crossing
  return std::min({segment_point_distance(a, b, c), segment_point_distance(a, b, d), segment_point_distance(c, d, a),
                   segment_point_distance(c, d, b)});
}

}  // namespace

struct CollisionWorld::Impl {
  // One FCL object per disc and box, one per convex piece of a polygon
  // (polygon.hpp's decomposition): the distance to a union of pieces is the
  // least distance to a piece from outside; inside, see polygon_signed_distance.
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
  struct ObjectInfo {
    int obstacle = -1;  // index into World::obstacles
    int sides = -1;     // polygon pieces: index into piece_sides
    int boundary = -1;  // pieces of a concave polygon: index into polygon_boundaries
    int outline = -1;   // boxes and polygon pieces: index into outlines
  };
  std::vector<ObjectInfo> infos;  // userData of each object points here
  std::vector<std::vector<int>> objects_of;  // per obstacle: its objects
  // Per polygon piece: the half-planes (as FCL half-spaces, world frame)
  // whose intersection is the piece (diagonals of the decomposition included).
  std::vector<std::vector<fcl::Halfspaced>> piece_sides;
  // Per concave polygon: its vertices, counter-clockwise (world frame).
  std::vector<std::vector<Vec2>> polygon_boundaries;
  // Per box and polygon piece: its corners (world frame), for the closed-form
  // queries that replace libccd's GJK, which allocates at every call (a
  // sphere against a convex prism, a capsule against anything): the step
  // allocates nothing.
  std::vector<std::vector<Vec2>> outlines;
  // The swept disc of the current swept query: the segment its centre moves along, its radius [m].
  Vec2 swept_from, swept_to;
  double swept_radius = 0.0;
  fcl::DynamicAABBTreeCollisionManagerd manager;
  fcl::detail::GJKSolver_libccd<double> solver;
  // Scratch query shapes: resized per query instead of made anew.
  std::shared_ptr<fcl::Sphered> disc = std::make_shared<fcl::Sphered>(1.0);
  std::shared_ptr<fcl::Capsuled> capsule = std::make_shared<fcl::Capsuled>(1.0, 1.0);
  fcl::CollisionObjectd disc_object{disc};
  fcl::CollisionObjectd capsule_object{capsule};
  mutable std::vector<fcl::ContactPointd> contacts;  // reserved once

  void place_disc(Vec2 centre, double radius) {
    disc->radius = radius;
    disc->computeLocalAABB();
    // A disc needs no rotation: the identity (what planar_transform(centre, 0) gives, without its sin and cos).
    fcl::Transform3d tf = fcl::Transform3d::Identity();
    tf.translation() = fcl::Vector3d(centre.x, centre.y, 0.0);
    disc_object.setTransform(tf);
    disc_object.computeAABB();
  }

  /// Signed distance of the placed disc to one obstacle object [m].
  double signed_distance(const fcl::CollisionObjectd& obstacle) const {
    const fcl::Transform3d& tf = obstacle.getTransform();
    const fcl::Transform3d& disc_tf = disc_object.getTransform();
    const auto* geometry = obstacle.collisionGeometry().get();
    switch (geometry->getNodeType()) {
      case fcl::GEOM_CYLINDER:
        return signed_distance(*static_cast<const fcl::Cylinderd*>(geometry), tf, disc_tf);
      case fcl::GEOM_BOX:
        return signed_distance(*static_cast<const fcl::Boxd*>(geometry), tf, disc_tf);
      case fcl::GEOM_CONVEX:
        return polygon_signed_distance(disc_tf, *static_cast<const ObjectInfo*>(obstacle.getUserData()));
      default:
        return -kInf;  // cannot happen: the constructor builds only the three shapes above
    }
  }

  // Polygon pieces, in closed form (libccd's GJK allocates at every call and
  // is good to ~1e-9 m; its MPR penetration depth is only directional, up to
  // 0.6 m off in a test): outside, the centre's distance to the piece's
  // boundary; inside, the depth: for a convex polygon (one piece) the nearest side's,
  // from FCL's half-space distances; for a piece of a concave polygon the
  // distance to the polygon's boundary (its edges as segments: a diagonal
  // between pieces is no surface).
  double polygon_signed_distance(const fcl::Transform3d& disc_tf, const ObjectInfo& info) const {
    const fcl::Vector3d centre = disc_tf.translation();
    double deepest_side = -kInf;  // max over sides of n.x - d: < 0 for every side iff inside
    for (const fcl::Halfspaced& side : piece_sides[static_cast<std::size_t>(info.sides)])
      deepest_side = std::max(deepest_side, side.signedDistance(centre));
    if (deepest_side < 0.0) {
      if (info.boundary < 0) return deepest_side - disc->radius;
      return polygon_distance(polygon_boundaries[static_cast<std::size_t>(info.boundary)], centre.x(), centre.y()) -
             disc->radius;
    }
    // Outside: the distance to the piece's boundary (exact, allocation-free).
    return polygon_distance(outlines[static_cast<std::size_t>(info.outline)], centre.x(), centre.y()) - disc->radius;
  }

  // FCL's shapeDistance returns false with distance -1 in penetration (and
  // for pairs it does not support); the depth then comes from shapeIntersect.
  template <class Shape>
  double signed_distance(const Shape& shape, const fcl::Transform3d& tf, const fcl::Transform3d& disc_tf) const {
    double distance = -1.0;
    if (solver.shapeDistance(*disc, disc_tf, shape, tf, &distance, nullptr, nullptr) && distance >= 0.0)
      return distance;
    contacts.clear();
    if (!solver.shapeIntersect(*disc, disc_tf, shape, tf, &contacts) || contacts.empty())
      return 0.0;  // neither separated nor overlapping within the solver's tolerance: touching
    double depth = 0.0;
    for (const fcl::ContactPointd& c : contacts) depth = std::max(depth, c.penetration_depth);
    return -depth;
  }

  // The swept disc (a capsule about the segment swept_from -> swept_to) and
  // one obstacle object, in closed form in the plane: a disc of radius R at c
  // is hit where the segment comes within swept_radius + R of c; a box or a
  // convex piece where an end of the segment lies inside it or the segment
  // comes within swept_radius of one of its edges. Touching counts as a hit.
  bool capsule_hits_disc(const fcl::Cylinderd& cylinder, const fcl::Transform3d& tf) const {
    const Vec2 c{tf.translation().x(), tf.translation().y()};
    return segment_point_distance(swept_from, swept_to, c) <= swept_radius + cylinder.radius;
  }
  bool capsule_hits_outline(const ObjectInfo& info) const {
    const std::vector<Vec2>& v = outlines[static_cast<std::size_t>(info.outline)];
    if (polygon_distance(v, swept_from.x, swept_from.y) <= swept_radius) return true;
    for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++)
      if (segment_segment_distance(swept_from, swept_to, v[j], v[i]) <= swept_radius) return true;
    return false;
  }

  struct DistanceQuery {
    const Impl* world;
    DistanceResult best{kInf, -1};
  };

  static bool on_distance_candidate(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data, double& bound) {
    auto* query = static_cast<DistanceQuery*>(data);
    const fcl::CollisionObjectd* obstacle = a == &query->world->disc_object ? b : a;
    const double d = query->world->signed_distance(*obstacle);
    if (d < query->best.distance) {
      query->best.distance = d;
      query->best.obstacle = static_cast<const ObjectInfo*>(obstacle->getUserData())->obstacle;
    }
    // The tree visits nodes whose box is nearer than `bound`. In penetration
    // the boxes of every overlapping obstacle are at distance 0, so the bound
    // stays just above 0 to visit them all and keep the deepest.
    bound = query->best.distance > 0.0 ? query->best.distance : std::numeric_limits<double>::denorm_min();
    return false;
  }

  struct OverlapQuery {
    const Impl* world;
    bool hit = false;
  };

  static bool on_overlap_candidate(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data) {
    auto* query = static_cast<OverlapQuery*>(data);
    const fcl::CollisionObjectd* obstacle = a == &query->world->disc_object ? b : a;
    query->hit = query->world->signed_distance(*obstacle) <= 0.0;
    return query->hit;  // stop at the first contact
  }

  struct SweptQuery {
    const Impl* world;
    bool hit = false;
  };

  static bool on_swept_candidate(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data) {
    auto* query = static_cast<SweptQuery*>(data);
    const fcl::CollisionObjectd* obstacle = a == &query->world->capsule_object ? b : a;
    const fcl::Transform3d& tf = obstacle->getTransform();
    const auto* geometry = obstacle->collisionGeometry().get();
    const auto& info = *static_cast<const ObjectInfo*>(obstacle->getUserData());
    switch (geometry->getNodeType()) {
      case fcl::GEOM_CYLINDER:
        query->hit = query->world->capsule_hits_disc(*static_cast<const fcl::Cylinderd*>(geometry), tf);
        break;
      case fcl::GEOM_BOX:
      case fcl::GEOM_CONVEX:
        query->hit = query->world->capsule_hits_outline(info);
        break;
      default:
        query->hit = true;  // cannot happen; an unknown shape counts as a contact, never as clear
    }
    return query->hit;  // stop at the first contact
  }
};

CollisionWorld::CollisionWorld(const World& world) : impl_(std::make_unique<Impl>()) {
  Impl& im = *impl_;
  // Tighter than FCL's defaults (1e-6) so that convex polygons come out near
  // the exact value; the closed forms for discs and boxes do not use them.
  im.solver.distance_tolerance = 1e-12;
  im.solver.collision_tolerance = 1e-12;
  im.solver.max_distance_iterations = 2000;
  im.solver.max_collision_iterations = 2000;
  im.contacts.reserve(16);

  // Prisms taller than any in-plane penetration can be deep, so their caps are
  // never the nearest feature (for a point in the slab the nearest point of a
  // prism lies in the same plane anyway).
  double extent = 1.0;
  for (const Obstacle& o : world.obstacles) {
    const Circle c = bounding_circle(o);
    extent = std::max(extent, std::abs(c.center.x) + std::abs(c.center.y) + c.radius);
  }
  const double half_depth = 4.0 * extent;

  im.objects_of.resize(world.obstacles.size());
  auto add_object = [&](std::unique_ptr<fcl::CollisionObjectd> object, Impl::ObjectInfo info) {
    object->computeAABB();
    im.objects_of[static_cast<std::size_t>(info.obstacle)].push_back(static_cast<int>(im.objects.size()));
    im.objects.push_back(std::move(object));
    im.infos.push_back(info);
  };
  for (std::size_t i = 0; i < world.obstacles.size(); ++i) {
    const Obstacle& o = world.obstacles[i];
    const int index = static_cast<int>(i);
    if (const auto* c = std::get_if<Circle>(&o.shape)) {
      add_object(std::make_unique<fcl::CollisionObjectd>(std::make_shared<fcl::Cylinderd>(c->radius, 2.0 * half_depth),
                                                         planar_transform(c->center, 0.0)),
                 {index, -1, -1});
    } else if (const auto* b = std::get_if<Box>(&o.shape)) {
      im.outlines.push_back(box_corners(*b));
      add_object(std::make_unique<fcl::CollisionObjectd>(
                     std::make_shared<fcl::Boxd>(b->size.x, b->size.y, 2.0 * half_depth), planar_transform(b->center, b->angle)),
                 {index, -1, -1, static_cast<int>(im.outlines.size()) - 1});
    } else {
      const Polygon& p = std::get<Polygon>(o.shape);
      const std::vector<std::vector<Vec2>> pieces = convex_decomposition(p.vertices);
      int boundary = -1;
      if (pieces.size() > 1) {
        boundary = static_cast<int>(im.polygon_boundaries.size());
        im.polygon_boundaries.push_back(p.vertices);
      }
      for (const std::vector<Vec2>& piece : pieces) {
        std::vector<fcl::Halfspaced> sides;
        const std::size_t n = piece.size();
        for (std::size_t k = 0; k < n; ++k) {
          const Vec2 a = piece[k], e = piece[(k + 1) % n];
          const fcl::Vector3d outward = fcl::Vector3d(e.y - a.y, a.x - e.x, 0.0).normalized();
          sides.emplace_back(outward, outward.dot(fcl::Vector3d(a.x, a.y, 0.0)));
        }
        const int side_index = static_cast<int>(im.piece_sides.size());
        im.piece_sides.push_back(std::move(sides));
        const Vec2 centre = bounding_circle(Obstacle{"", Polygon{piece}}).center;
        im.outlines.push_back(piece);
        add_object(std::make_unique<fcl::CollisionObjectd>(polygon_prism(piece, centre, half_depth),
                                                           planar_transform(centre, 0.0)),
                   {index, side_index, boundary, static_cast<int>(im.outlines.size()) - 1});
      }
    }
  }
  // userData points into infos, complete from here on.
  for (std::size_t k = 0; k < im.objects.size(); ++k) im.objects[k]->setUserData(&im.infos[k]);
  // Moving obstacles stay out of the tree: they are queried one by one where
  // they are (obstacle_distance, obstacle_swept_collides; the safety monitor).
  std::vector<fcl::CollisionObjectd*> objects;
  for (std::size_t k = 0; k < im.objects.size(); ++k)
    if (!world.obstacles[static_cast<std::size_t>(im.infos[k].obstacle)].motion) objects.push_back(im.objects[k].get());
  // Build the tree on the boxes' centres' Morton codes (init level 1): the
  // default (topdown_0 over all of them) splits along the longest extent of
  // the boxes, which for these tall prisms is z, where every centre is 0: the
  // tree's halves would then be arbitrary, and a query visits nearly every
  // obstacle (measured: 40 us per disc at 10000 obstacles, 1.5 us after).
  // Boxes that share a Morton code are split by topdown_0, the median split,
  // which always halves them: FCL 0.7's topdown_1 (the mean split) puts
  // boxes with one centre (concentric discs, duplicates) all on one side
  // and recurses until the stack overflows (fuzz_step found it).
  im.manager.tree_init_level = 1;
  im.manager.tree_topdown_level = 0;
  im.manager.registerObjects(objects);
  im.manager.setup();
}

CollisionWorld::~CollisionWorld() = default;

std::size_t CollisionWorld::num_obstacles() const { return impl_->objects_of.size(); }

DistanceResult CollisionWorld::disc_distance(Vec2 centre, double radius) const {
  Impl& im = *impl_;
  im.place_disc(centre, radius);
  Impl::DistanceQuery query{&im};
  im.manager.distance(&im.disc_object, &query, Impl::on_distance_candidate);
  return query.best;
}

bool CollisionWorld::disc_collides(Vec2 centre, double radius) const {
  // A boolean broadphase query that stops at the first overlap: cheaper than
  // the distance for a planner's validity checks.
  Impl& im = *impl_;
  im.place_disc(centre, radius);
  Impl::OverlapQuery query{&im};
  im.manager.collide(&im.disc_object, &query, Impl::on_overlap_candidate);
  return query.hit;
}

namespace {

/// Places the capsule swept by a disc of `radius` from `from` to `to` (length > 0).
void place_capsule(fcl::Capsuled& capsule, fcl::CollisionObjectd& object, Vec2 from, Vec2 to, double radius) {
  const Vec2 d = to - from;
  const double length = norm(d);
  // The capsule's axis is its local z: turn z onto the direction of motion.
  capsule.radius = radius;
  capsule.lz = length;
  capsule.computeLocalAABB();
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.translation() = fcl::Vector3d(0.5 * (from.x + to.x), 0.5 * (from.y + to.y), 0.0);
  tf.linear() = Eigen::Quaterniond::FromTwoVectors(fcl::Vector3d::UnitZ(), fcl::Vector3d(d.x, d.y, 0.0) / length)
                    .toRotationMatrix();
  object.setTransform(tf);
  object.computeAABB();
}

}  // namespace

bool CollisionWorld::obstacle_swept_collides(std::size_t obstacle, Vec2 from, Vec2 to, double radius) const {
  Impl& im = *impl_;
  if (obstacle >= im.objects_of.size()) throw std::out_of_range("CollisionWorld::obstacle_swept_collides: no such obstacle");
  if (!(norm(to - from) > 0.0)) return obstacle_distance(obstacle, to, radius) <= 0.0;
  place_capsule(*im.capsule, im.capsule_object, from, to, radius);
  im.swept_from = from;
  im.swept_to = to;
  im.swept_radius = radius;
  Impl::SweptQuery query{&im};
  for (int k : im.objects_of[obstacle]) {  // a polygon's pieces: any of them
    Impl::on_swept_candidate(&im.capsule_object, im.objects[static_cast<std::size_t>(k)].get(), &query);
    if (query.hit) break;
  }
  return query.hit;
}

bool CollisionWorld::swept_disc_collides(Vec2 from, Vec2 to, double radius) const {
  Impl& im = *impl_;
  if (!(norm(to - from) > 0.0)) return disc_collides(to, radius);
  place_capsule(*im.capsule, im.capsule_object, from, to, radius);
  im.swept_from = from;
  im.swept_to = to;
  im.swept_radius = radius;
  Impl::SweptQuery query{&im};
  im.manager.collide(&im.capsule_object, &query, Impl::on_swept_candidate);
  return query.hit;
}

double CollisionWorld::obstacle_distance(std::size_t obstacle, Vec2 centre, double radius) const {
  Impl& im = *impl_;
  if (obstacle >= im.objects_of.size()) throw std::out_of_range("CollisionWorld::obstacle_distance: no such obstacle");
  im.place_disc(centre, radius);
  double distance = kInf;  // a polygon's pieces: the least (see polygon_signed_distance)
  for (int k : im.objects_of[obstacle]) distance = std::min(distance, im.signed_distance(*im.objects[static_cast<std::size_t>(k)]));
  return distance;
}

}  // namespace lcform::collision
