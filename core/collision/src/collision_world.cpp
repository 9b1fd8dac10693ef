// The collision world with FCL: one prism per obstacle in a dynamic AABB
// tree, a sphere for the robot's disc and a capsule for its swept disc (shape
// choices and accuracy: collision_world.hpp).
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

struct CollisionWorld::Impl {
  // One FCL object per disc and box, one per convex piece of a polygon
  // (polygon.hpp's decomposition): the distance to a union of pieces is the
  // least distance to a piece from outside; inside, see polygon_signed_distance.
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
  struct ObjectInfo {
    int obstacle = -1;  // index into World::obstacles
    int sides = -1;     // polygon pieces: index into piece_sides
    int boundary = -1;  // pieces of a concave polygon: index into polygon_boundaries
  };
  std::vector<ObjectInfo> infos;  // userData of each object points here
  std::vector<std::vector<int>> objects_of;  // per obstacle: its objects
  // Per polygon piece: the half-planes (as FCL half-spaces, world frame)
  // whose intersection is the piece (diagonals of the decomposition included).
  std::vector<std::vector<fcl::Halfspaced>> piece_sides;
  // Per concave polygon: its vertices, counter-clockwise (world frame).
  std::vector<std::vector<Vec2>> polygon_boundaries;
  fcl::DynamicAABBTreeCollisionManagerd manager;
  fcl::detail::GJKSolver_libccd<double> solver;
  // Scratch query shapes: resized per query instead of made anew.
  std::shared_ptr<fcl::Sphered> disc = std::make_shared<fcl::Sphered>(1.0);
  fcl::Sphered centre_point{0.0};  // the disc's centre alone, for GJK against polygons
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
        return polygon_signed_distance(*static_cast<const fcl::Convexd*>(geometry), tf, disc_tf,
                                       *static_cast<const ObjectInfo*>(obstacle.getUserData()));
      default:
        return -kInf;  // cannot happen: the constructor builds only the three shapes above
    }
  }

  // Polygon pieces: libccd's GJK gives the centre's distance to the prism
  // when the centre is outside (to ~1e-9 m); its MPR penetration depth is
  // only directional (up to 0.6 m off in a test), so with the centre inside
  // the depth is exact: for a convex polygon (one piece) the nearest side's,
  // from FCL's half-space distances; for a piece of a concave polygon the
  // distance to the polygon's boundary (its edges as segments: a diagonal
  // between pieces is no surface).
  double polygon_signed_distance(const fcl::Convexd& prism, const fcl::Transform3d& tf,
                                 const fcl::Transform3d& disc_tf, const ObjectInfo& info) const {
    const fcl::Vector3d centre = disc_tf.translation();
    double deepest_side = -kInf;  // max over sides of n.x - d: < 0 for every side iff inside
    for (const fcl::Halfspaced& side : piece_sides[static_cast<std::size_t>(info.sides)])
      deepest_side = std::max(deepest_side, side.signedDistance(centre));
    if (deepest_side < 0.0) {
      if (info.boundary < 0) return deepest_side - disc->radius;
      return polygon_distance(polygon_boundaries[static_cast<std::size_t>(info.boundary)], centre.x(), centre.y()) -
             disc->radius;
    }
    double distance = -1.0;
    if (solver.shapeDistance(centre_point, disc_tf, prism, tf, &distance, nullptr, nullptr) && distance >= 0.0)
      return distance - disc->radius;
    return -disc->radius;  // on the boundary within GJK's tolerance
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

  template <class Shape>
  bool capsule_hits(const Shape& shape, const fcl::Transform3d& tf) const {
    return solver.shapeIntersect(*capsule, capsule_object.getTransform(), shape, tf, nullptr);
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
    switch (geometry->getNodeType()) {
      case fcl::GEOM_CYLINDER:
        query->hit = query->world->capsule_hits(*static_cast<const fcl::Cylinderd*>(geometry), tf);
        break;
      case fcl::GEOM_BOX:
        query->hit = query->world->capsule_hits(*static_cast<const fcl::Boxd*>(geometry), tf);
        break;
      case fcl::GEOM_CONVEX:
        query->hit = query->world->capsule_hits(*static_cast<const fcl::Convexd*>(geometry), tf);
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
      add_object(std::make_unique<fcl::CollisionObjectd>(
                     std::make_shared<fcl::Boxd>(b->size.x, b->size.y, 2.0 * half_depth), planar_transform(b->center, b->angle)),
                 {index, -1, -1});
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
        add_object(std::make_unique<fcl::CollisionObjectd>(polygon_prism(piece, centre, half_depth),
                                                           planar_transform(centre, 0.0)),
                   {index, side_index, boundary});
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
  // Build the tree by the split that balances the boxes' centres (FCL's
  // topdown_1). The default (topdown_0) splits along the longest extent of
  // the boxes, which for these tall prisms is z, where every centre is 0: the
  // tree's halves would then be arbitrary, and a query visits nearly every
  // obstacle (measured: 40 us per disc at 10000 obstacles, 1.5 us after).
  im.manager.tree_init_level = 1;
  im.manager.tree_topdown_level = 1;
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
