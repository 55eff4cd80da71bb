// ObjectFactory: shaped meshes for road users and clutter.
//
// Size ranges (metres) follow the KITTI training labels: Car l 3.2-5.5, w 1.4-2.0, h 1.3-1.9;
// Van l 4.4-6.0, w 1.8-2.2, h 1.9-2.6; Truck l 6-12, w 2.3-2.6, h 2.8-3.8; Pedestrian h 1.4-2.0;
// Cyclist l 1.6-1.9 (bicycle), h 1.5-1.9 (rider on the bike).  Body proportions of people
// follow Drillis & Contini (1966): hip height 0.53 H, shoulder height 0.82 H, head 0.13 H,
// shoulder width ~0.26 H, arm length 0.44 H.
#include "pcl_vote3deep/simulation/object_factory.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "pcl_vote3deep/geometry/angle.h"

namespace pcl_vote3deep {

namespace {

// Vehicle paints whose 905 nm intensity is near 0 (see randomVehicleShape): their share and the
// largest factor on their reported reflectance (uniform in 0 .. it); the other paints report
// 1 .. kLightPaintMaxScale times the albedo's reflectance.  Tuned to the points in the Car boxes
// of data/kitti_sample + data/kitti_extra (docs/simulation.md, "Dark car paint").
constexpr double kDarkPaintShare = 0.3;
constexpr double kDarkPaintMaxScale = 0.1;
constexpr double kLightPaintMaxScale = 1.5;

// Frustum from a to b (radii r0 at a, r1 at b): a limb or a tube.
void addLimb(TriangleMesh& m, const Eigen::Vector3f& a, const Eigen::Vector3f& b, float r0,
             float r1, MaterialId mat, int segments = 8) {
  const Eigen::Vector3f d = b - a;
  const float len = d.norm();
  if (len < 1e-4f) return;
  const Eigen::Quaternionf q =
      Eigen::Quaternionf::FromTwoVectors(Eigen::Vector3f::UnitZ(), d / len);
  Eigen::Affine3f pose = Eigen::Affine3f::Identity();
  pose.translate(a);
  pose.rotate(q);
  m.addFrustum(r0, r1, len, segments, mat, pose);
}

Eigen::Affine3f at(float x, float y, float z) {
  Eigen::Affine3f t = Eigen::Affine3f::Identity();
  t.translate(Eigen::Vector3f(x, y, z));
  return t;
}

// Wheel: cylinder along y centred at (x, y, r).
void addWheel(TriangleMesh& m, float x, float y, float r, float width) {
  // The cylinder's local z maps to -y: it spans [y, y + width].
  Eigen::Affine3f pose = at(x, y + width, r);
  pose.rotate(Eigen::AngleAxisf(kPiF / 2, Eigen::Vector3f::UnitX()));
  m.addCylinder(r, width, 14, MaterialId::Tire, pose);
}

// Spoked bicycle wheel: a hoop of small boxes (spokes are invisible to the sensor).
void addBikeWheel(TriangleMesh& m, float x, float r) {
  const int n = 14;
  for (int i = 0; i < n; ++i) {
    const float a0 = 2 * kPiF * i / n, a1 = 2 * kPiF * (i + 1) / n;
    const Eigen::Vector3f p0(x + r * std::cos(a0), 0.0f, r + r * std::sin(a0));
    const Eigen::Vector3f p1(x + r * std::cos(a1), 0.0f, r + r * std::sin(a1));
    addLimb(m, p0, p1, 0.025f, 0.025f, MaterialId::Tire, 4);
  }
  addLimb(m, Eigen::Vector3f(x, -0.05f, r), Eigen::Vector3f(x, 0.05f, r), 0.04f, 0.04f,
          MaterialId::BikeFrame, 6);
}

// Cabin between windscreen base xf and rear-window base xr at height z0, roof at z1, with
// windscreen/rear window run-in lengths; glass sides and panes, painted roof.
void addCabin(TriangleMesh& m, float xf, float xr, float ws, float rw, float z0, float z1,
              float hw_bottom, float hw_top) {
  const Eigen::Vector3f fl(xf, hw_bottom, z0), fr(xf, -hw_bottom, z0);
  const Eigen::Vector3f rl(xr, hw_bottom, z0), rr(xr, -hw_bottom, z0);
  const Eigen::Vector3f tfl(xf - ws, hw_top, z1), tfr(xf - ws, -hw_top, z1);
  const Eigen::Vector3f trl(xr + rw, hw_top, z1), trr(xr + rw, -hw_top, z1);
  m.addQuad(fl, fr, tfr, tfl, MaterialId::Glass);       // windscreen
  m.addQuad(rr, rl, trl, trr, MaterialId::Glass);       // rear window
  m.addQuad(tfl, tfr, trr, trl, MaterialId::CarPaint);  // roof
  m.addQuad(fl, tfl, trl, rl, MaterialId::Glass);       // left windows
  m.addQuad(fr, rr, trr, tfr, MaterialId::Glass);       // right windows
  // Pillars (A and C) as thin painted strips along the pane edges (inside the cabin's bounds).
  const Eigen::Vector3f in_l(0, -0.05f, 0), in_r(0, 0.05f, 0), down(0, 0, -0.05f);
  addLimb(m, fl + in_l, tfl + in_l + down, 0.04f, 0.04f, MaterialId::CarPaint, 4);
  addLimb(m, fr + in_r, tfr + in_r + down, 0.04f, 0.04f, MaterialId::CarPaint, 4);
  addLimb(m, rl + in_l, trl + in_l + down, 0.045f, 0.045f, MaterialId::CarPaint, 4);
  addLimb(m, rr + in_r, trr + in_r + down, 0.045f, 0.045f, MaterialId::CarPaint, 4);
}

void addPlatesAndLights(TriangleMesh& m, float xf, float xr, float hw, float z_plate, float z_light,
                        bool front_lights) {
  const float pw = 0.26f, ph = 0.06f;
  m.addBox(Eigen::Vector3f(xf - 0.01f, -pw, z_plate - ph), Eigen::Vector3f(xf, pw, z_plate + ph),
           MaterialId::Plate);
  m.addBox(Eigen::Vector3f(xr, -pw, z_plate - ph), Eigen::Vector3f(xr + 0.01f, pw, z_plate + ph),
           MaterialId::Plate);
  for (float s : {-1.0f, 1.0f}) {
    const float y0 = s * (hw - 0.28f), y1 = s * (hw - 0.04f);
    m.addBox(Eigen::Vector3f(xr, std::min(y0, y1), z_light - 0.07f),
             Eigen::Vector3f(xr + 0.01f, std::max(y0, y1), z_light + 0.07f), MaterialId::Light);
    if (front_lights)
      m.addBox(Eigen::Vector3f(xf - 0.01f, std::min(y0, y1), z_light - 0.06f),
               Eigen::Vector3f(xf, std::max(y0, y1), z_light + 0.06f), MaterialId::Light);
  }
}

// Shifts a road user's mesh so that it stands on z = 0 (its lowest point touches the ground):
// limbs, tyres and hoops would otherwise dip a few centimetres below it.
SceneObject grounded(SceneObject o) {
  const Eigen::AlignedBox3f b = o.mesh.bounds();
  if (!b.isEmpty() && b.min().z() != 0.0f) {
    Eigen::Affine3f t = Eigen::Affine3f::Identity();
    t.translate(Eigen::Vector3f(0, 0, -b.min().z()));
    o.mesh.transform(t);
  }
  return o;
}

}  // namespace

VehicleShape ObjectFactory::randomVehicleShape(ObjectClass c, SimRandom& rng) {
  VehicleShape s;
  s.object_class = c;
  const double brightness = rng.uniform();
  s.albedo_scale = static_cast<float>(0.35 + (1.6 - 0.35) * brightness);  // uniform(0.35, 1.6)
  // Paint colour at 905 nm: a share of the paints (black, dark blue/grey, many metallics) return
  // with a reported intensity near 0 -- KITTI cars within 40 m have 57 % of their points below
  // 0.05 -- while the pulse still returns as from any painted surface, so only the reported
  // reflectance is scaled (VehicleShape::paint_reflectance_scale), not albedo_scale.  Drawn from
  // a stream keyed by the brightness draw so that the caller's stream, and with it the scene, is
  // the same as without it.
  std::uint64_t key = 0;
  static_assert(sizeof(key) == sizeof(brightness));
  std::memcpy(&key, &brightness, sizeof(key));
  SimRandom paint(key, 0x5041494E54ull /* "PAINT" */);
  s.paint_reflectance_scale = static_cast<float>(paint.bernoulli(kDarkPaintShare)
                                                     ? paint.uniform(0.0, kDarkPaintMaxScale)
                                                     : paint.uniform(1.0, kLightPaintMaxScale));
  if (c == ObjectClass::Van) {
    s.length = static_cast<float>(rng.uniform(4.4, 6.0));
    s.width = static_cast<float>(rng.uniform(1.8, 2.2));
    s.height = static_cast<float>(rng.uniform(1.9, 2.6));
    s.hood_fraction = static_cast<float>(rng.uniform(0.12, 0.2));
    s.trunk_fraction = 0.0f;
    s.wheel_radius = static_cast<float>(rng.uniform(0.32, 0.38));
  } else if (c == ObjectClass::Truck) {
    s.length = static_cast<float>(rng.uniform(6.0, 12.0));
    s.width = static_cast<float>(rng.uniform(2.3, 2.6));
    s.height = static_cast<float>(rng.uniform(2.8, 3.8));
    s.hood_fraction = 0.0f;
    s.trunk_fraction = 0.0f;
    s.wheel_radius = static_cast<float>(rng.uniform(0.45, 0.55));
  } else {
    s.object_class = ObjectClass::Car;
    // KITTI cars: l 3.2-5.5 (mean ~3.9), w 1.4-2.0 (mean 1.6), h 1.3-1.9 (mean 1.5).
    s.length = static_cast<float>(std::clamp(rng.normal(3.95, 0.45), 3.2, 5.5));
    s.width = static_cast<float>(std::clamp(rng.normal(1.63, 0.11), 1.4, 2.0));
    s.height = static_cast<float>(std::clamp(rng.normal(1.52, 0.14), 1.3, 1.9));
    s.hood_fraction = static_cast<float>(rng.uniform(0.22, 0.32));
    s.trunk_fraction = static_cast<float>(rng.uniform(0.08, 0.24));  // hatchback .. saloon
    s.wheel_radius = static_cast<float>(rng.uniform(0.29, 0.35));
  }
  return s;
}

SceneObject ObjectFactory::makeVehicle(const VehicleShape& s) {
  SceneObject o;
  o.object_class = s.object_class;
  o.albedo_scale = s.albedo_scale;
  o.paint_reflectance_scale = s.paint_reflectance_scale;
  TriangleMesh& m = o.mesh;
  const float L = s.length, W = s.width, H = s.height, r = s.wheel_radius;
  const float xf = 0.5f * L - 0.01f, xr = -0.5f * L + 0.01f;  // plates/lights add the 1 cm
  const float hw = 0.5f * W;
  const float clearance = std::max(0.12f, 0.55f * r);
  const float wheel_w = 0.2f;
  const float axle = std::min(0.5f * L - 0.65f * r - 0.25f, 0.5f * L - 0.7f);
  if (s.object_class == ObjectClass::Truck) {
    // Cab (about 2 m long) and a cargo box; 3 axles.
    const float cab_len = 2.0f, gap = 0.25f;
    const float cab_top = H * 0.82f;
    m.addBox(Eigen::Vector3f(xf - cab_len, -hw + 0.05f, clearance + 0.2f),
             Eigen::Vector3f(xf, hw - 0.05f, cab_top * 0.6f), MaterialId::CarPaint);
    m.addBox(Eigen::Vector3f(xf - cab_len, -hw + 0.05f, cab_top * 0.6f),
             Eigen::Vector3f(xf - 0.6f, hw - 0.05f, cab_top), MaterialId::CarPaint);
    m.addQuad(Eigen::Vector3f(xf, hw - 0.1f, cab_top * 0.6f),
              Eigen::Vector3f(xf, -hw + 0.1f, cab_top * 0.6f),
              Eigen::Vector3f(xf - 0.6f, -hw + 0.1f, cab_top),
              Eigen::Vector3f(xf - 0.6f, hw - 0.1f, cab_top), MaterialId::Glass);
    m.addBox(Eigen::Vector3f(xr, -hw, clearance + 0.5f), Eigen::Vector3f(xf - cab_len - gap, hw, H),
             MaterialId::CarPaint);
    m.addBox(Eigen::Vector3f(xr + 0.3f, -hw + 0.3f, clearance),
             Eigen::Vector3f(xf - 0.3f, hw - 0.3f, clearance + 0.5f), MaterialId::PoleMetal);
    for (float x : {xf - 0.9f, xr + 1.6f, xr + 0.5f + 2 * r})
      for (float y : {-hw + 0.05f, hw - 0.05f - 0.3f}) addWheel(m, x, y, r, 0.3f);
    addPlatesAndLights(m, xf, xr, hw, clearance + 0.3f, clearance + 0.5f, true);
    return grounded(std::move(o));
  }
  const float belt = s.object_class == ObjectClass::Van ? 0.48f * H : 0.56f * H;
  const float xws = xf - s.hood_fraction * L;   // windscreen base
  const float xrw = xr + s.trunk_fraction * L;  // rear window base
  // Lower body: a side profile with a sloping nose and hood, extruded across the width.
  std::vector<Eigen::Vector2f> profile = {{xr, clearance + 0.05f},
                                          {xr + 0.15f, clearance},
                                          {xf - 0.2f, clearance},
                                          {xf, clearance + 0.12f},
                                          {xf, belt * 0.78f},
                                          {xf - 0.25f, belt * 0.93f},
                                          {xws, belt},
                                          {xrw, belt},
                                          {xr, belt * 0.95f}};
  m.addExtrudedProfile(profile, hw, MaterialId::CarPaint);
  if (s.object_class == ObjectClass::Van) {
    // Tall cargo body behind a steep windscreen.
    const float xcab = xws - 0.55f;
    addCabin(m, xws, xcab - 0.01f, 0.5f, 0.0f, belt, H, hw - 0.04f, hw - 0.1f);
    m.addBox(Eigen::Vector3f(xr, -hw + 0.02f, belt - 0.01f), Eigen::Vector3f(xcab, hw - 0.02f, H),
             MaterialId::CarPaint);
  } else {
    const float cabin_len = xws - xrw;
    addCabin(m, xws, xrw, 0.38f * cabin_len, 0.2f * cabin_len + 0.1f, belt, H, hw - 0.06f,
             hw - 0.2f);
    // Interior seen through the glass: seat backs with head rests, dashboard.
    const float seat_top = belt + 0.55f * (H - belt);
    for (float xs : {xws - 0.75f, xws - 0.75f - 0.85f})
      if (xs - 0.15f > xrw)
        m.addBox(Eigen::Vector3f(xs - 0.15f, -hw + 0.3f, belt - 0.3f),
                 Eigen::Vector3f(xs, hw - 0.3f, seat_top), MaterialId::Clothing);
    m.addBox(Eigen::Vector3f(xws - 0.35f, -hw + 0.15f, belt - 0.2f),
             Eigen::Vector3f(xws - 0.05f, hw - 0.15f, belt + 0.08f), MaterialId::Tire);
  }
  for (float x : {axle, -axle})
    for (float y : {-hw + 0.04f, hw - 0.04f - wheel_w}) addWheel(m, x, y, r, wheel_w);
  addPlatesAndLights(m, xf, xr, hw, clearance + 0.28f, belt * 0.85f, true);
  return grounded(std::move(o));
}

PersonShape ObjectFactory::randomPersonShape(SimRandom& rng, bool sitting) {
  PersonShape p;
  p.height = static_cast<float>(std::clamp(rng.normal(1.74, 0.11), 1.4, 2.0));
  p.shoulder_width = p.height * static_cast<float>(rng.uniform(0.23, 0.28));
  p.depth = static_cast<float>(rng.uniform(0.2, 0.32));
  p.clothing_albedo_scale = static_cast<float>(rng.uniform(0.4, 1.6));
  p.gait_phase = static_cast<float>(rng.uniform(0, 2 * kPiF));
  if (sitting) {
    p.pose = PedestrianPose::Sitting;
  } else {
    const double u = rng.uniform();
    p.pose = u < 0.55 ? PedestrianPose::Walking
                      : (u < 0.9 ? PedestrianPose::Standing : PedestrianPose::ArmsRaised);
  }
  return p;
}

SceneObject ObjectFactory::makePerson(const PersonShape& p) {
  SceneObject o;
  o.object_class =
      p.pose == PedestrianPose::Sitting ? ObjectClass::PersonSitting : ObjectClass::Pedestrian;
  o.albedo_scale = p.clothing_albedo_scale;
  TriangleMesh& m = o.mesh;
  const float H = p.height;
  const float sw = 0.5f * p.shoulder_width;
  const float head_r = 0.065f * H;
  const float leg_r = 0.065f * H * 0.9f;
  const float hip_w = 0.09f * H;
  const float arm_len = 0.40f * H;
  const bool sitting = p.pose == PedestrianPose::Sitting;
  // Hip height: standing 0.53 H; sitting on a seat 0.45 m high.
  const float hip_z = sitting ? 0.45f + 0.06f : 0.53f * H;
  const float torso_top = hip_z + 0.29f * H;  // shoulders
  const float swing = p.pose == PedestrianPose::Walking ? 0.45f * std::sin(p.gait_phase) : 0.03f;
  // Legs.
  for (int side = -1; side <= 1; side += 2) {
    const Eigen::Vector3f hip(0.0f, side * hip_w, hip_z);
    if (sitting) {
      const Eigen::Vector3f knee(0.25f * H, side * hip_w * 1.1f, hip_z + 0.02f);
      const Eigen::Vector3f foot(0.27f * H, side * hip_w * 1.1f, 0.0f);
      addLimb(m, hip, knee, leg_r, leg_r * 0.8f, MaterialId::Clothing);
      addLimb(m, knee, foot, leg_r * 0.75f, leg_r * 0.55f, MaterialId::Clothing);
    } else {
      const float a = side * swing;  // opposite legs swing opposite
      const float leg_len = hip_z;
      const Eigen::Vector3f foot(leg_len * std::sin(a), side * hip_w * 0.9f,
                                 hip_z - leg_len * std::cos(a));
      const Eigen::Vector3f knee = 0.5f * (hip + foot) + Eigen::Vector3f(0.03f, 0, 0);
      addLimb(m, hip, knee, leg_r, leg_r * 0.8f, MaterialId::Clothing);
      addLimb(m, knee, Eigen::Vector3f(foot.x(), foot.y(), 0.0f), leg_r * 0.75f, leg_r * 0.55f,
              MaterialId::Clothing);
      m.addBox(Eigen::Vector3f(foot.x() - 0.05f, foot.y() - 0.045f, 0.0f),
               Eigen::Vector3f(foot.x() + 0.2f, foot.y() + 0.045f, 0.08f), MaterialId::Clothing);
    }
  }
  // Torso: elliptic frustum from hips to shoulders (scaled cylinder).
  {
    Eigen::Affine3f pose = at(0.0f, 0.0f, hip_z - 0.04f);
    pose.scale(Eigen::Vector3f(p.depth / (2.0f * sw), 1.0f, 1.0f));
    m.addFrustum(sw * 0.85f, sw, torso_top - hip_z + 0.04f, 10, MaterialId::Clothing, pose);
  }
  // Neck and head.
  addLimb(m, Eigen::Vector3f(0, 0, torso_top - 0.02f), Eigen::Vector3f(0, 0, torso_top + 0.06f),
          0.05f, 0.05f, MaterialId::Skin, 6);
  m.addEllipsoid(Eigen::Vector3f(head_r * 1.05f, head_r * 0.9f, head_r * 1.15f), 6, 8,
                 MaterialId::Skin,
                 at(0.0f, 0.0f, H - (sitting ? 0.53f * H - hip_z : 0.0f) - head_r * 1.15f));
  // Arms.
  for (int side = -1; side <= 1; side += 2) {
    const Eigen::Vector3f shoulder(0.0f, side * (sw + 0.02f), torso_top - 0.03f);
    Eigen::Vector3f hand;
    if (p.pose == PedestrianPose::ArmsRaised && side > 0) {
      hand = shoulder + Eigen::Vector3f(0.3f * arm_len, 0.25f * arm_len, 0.45f * arm_len);
    } else if (p.pose == PedestrianPose::ArmsRaised) {
      // Holding a phone / bag in front.
      hand = shoulder + Eigen::Vector3f(0.55f * arm_len, -0.1f * side * arm_len, -0.55f * arm_len);
    } else if (sitting) {
      hand = shoulder + Eigen::Vector3f(0.45f * arm_len, 0.05f * side, -0.75f * arm_len);
    } else {
      const float a = -side * swing * 0.8f;
      hand =
          shoulder + Eigen::Vector3f(arm_len * std::sin(a), side * 0.05f, -arm_len * std::cos(a));
    }
    const Eigen::Vector3f elbow =
        0.5f * (shoulder + hand) + Eigen::Vector3f(-0.02f, side * 0.02f, 0);
    addLimb(m, shoulder, elbow, 0.045f, 0.04f, MaterialId::Clothing, 6);
    addLimb(m, elbow, hand, 0.038f, 0.03f, MaterialId::Skin, 6);
  }
  return grounded(std::move(o));
}

SceneObject ObjectFactory::makeCyclist(const PersonShape& rider, float bike_length) {
  SceneObject o;
  o.object_class = ObjectClass::Cyclist;
  o.albedo_scale = rider.clothing_albedo_scale;
  TriangleMesh& m = o.mesh;
  const float wr = 0.34f;  // 28" wheel radius
  const float half = 0.5f * bike_length;
  const float xf = half - wr, xr = -half + wr;  // hubs
  addBikeWheel(m, xf, wr);
  addBikeWheel(m, xr, wr);
  // Frame: seat tube, top tube, down tube, chain stays, fork, handlebar.
  const float H = rider.height;
  const Eigen::Vector3f bb(xr + 0.42f * (xf - xr), 0.0f, 0.3f);  // bottom bracket
  const Eigen::Vector3f seat(xr + 0.28f * (xf - xr), 0.0f, 0.45f * H + 0.05f);
  const Eigen::Vector3f head(xf - 0.12f, 0.0f, 0.45f * H + 0.1f);
  const Eigen::Vector3f bar(xf - 0.2f, 0.0f, 0.45f * H + 0.2f);
  const MaterialId f = MaterialId::BikeFrame;
  addLimb(m, bb, seat, 0.02f, 0.02f, f, 5);
  addLimb(m, seat, head, 0.02f, 0.02f, f, 5);
  addLimb(m, bb, head, 0.025f, 0.025f, f, 5);
  addLimb(m, bb, Eigen::Vector3f(xr, 0, wr), 0.015f, 0.015f, f, 5);
  addLimb(m, seat, Eigen::Vector3f(xr, 0, wr), 0.015f, 0.015f, f, 5);
  addLimb(m, head, Eigen::Vector3f(xf, 0, wr), 0.018f, 0.018f, f, 5);
  addLimb(m, head, bar, 0.018f, 0.018f, f, 5);
  addLimb(m, bar + Eigen::Vector3f(0, -0.3f, 0), bar + Eigen::Vector3f(0, 0.3f, 0), 0.015f, 0.015f,
          f, 5);
  m.addBox(seat + Eigen::Vector3f(-0.12f, -0.07f, 0.0f), seat + Eigen::Vector3f(0.1f, 0.07f, 0.05f),
           f);
  // Rider: hip on the saddle, torso leaning forward to the bar, legs on the pedals.
  const float leg_r = 0.06f * H * 0.9f;
  const Eigen::Vector3f hip = seat + Eigen::Vector3f(0.0f, 0.0f, 0.1f);
  const float lean = 0.7f;  // rad from vertical
  const float torso_len = 0.3f * H;
  const Eigen::Vector3f shoulder_c =
      hip + torso_len * Eigen::Vector3f(std::sin(lean), 0, std::cos(lean));
  const float sw = 0.5f * rider.shoulder_width;
  {
    const Eigen::Vector3f d = shoulder_c - hip;
    Eigen::Affine3f pose = Eigen::Affine3f::Identity();
    pose.translate(hip);
    pose.rotate(Eigen::Quaternionf::FromTwoVectors(Eigen::Vector3f::UnitZ(), d.normalized()));
    pose.scale(Eigen::Vector3f(rider.depth / (2.0f * sw), 1.0f, 1.0f));
    m.addFrustum(sw * 0.8f, sw, d.norm(), 10, MaterialId::Clothing, pose);
  }
  const float head_r = 0.065f * H;
  m.addEllipsoid(Eigen::Vector3f(head_r * 1.1f, head_r * 0.95f, head_r * 1.1f), 6, 8,
                 MaterialId::Skin,
                 at(shoulder_c.x() + 0.1f, 0.0f, shoulder_c.z() + 0.08f + head_r));
  const float crank = 0.17f;
  for (int side = -1; side <= 1; side += 2) {
    const float phase = rider.gait_phase + (side > 0 ? 0.0f : kPiF);
    const Eigen::Vector3f pedal =
        bb + Eigen::Vector3f(crank * std::cos(phase), side * 0.12f, crank * std::sin(phase));
    const Eigen::Vector3f h = hip + Eigen::Vector3f(0, side * 0.09f, 0);
    // Knee: forward-up of the hip-pedal midpoint (two-link leg).
    const Eigen::Vector3f mid = 0.5f * (h + pedal);
    const float seg = 0.26f * H;
    const float half_d = 0.5f * (pedal - h).norm();
    const float bend = std::sqrt(std::max(0.0f, seg * seg - half_d * half_d));
    Eigen::Vector3f perp = (pedal - h).cross(Eigen::Vector3f::UnitY()).normalized();
    if (perp.x() < 0) perp = -perp;
    const Eigen::Vector3f knee = mid + bend * perp;
    addLimb(m, h, knee, leg_r, leg_r * 0.8f, MaterialId::Clothing);
    addLimb(m, knee, pedal, leg_r * 0.75f, leg_r * 0.55f, MaterialId::Clothing);
    const Eigen::Vector3f shoulder = shoulder_c + Eigen::Vector3f(0, side * sw, 0);
    const Eigen::Vector3f hand = bar + Eigen::Vector3f(0, side * 0.25f, 0.02f);
    addLimb(m, shoulder, hand, 0.045f, 0.035f, MaterialId::Clothing, 6);
  }
  return grounded(std::move(o));
}

SceneObject ObjectFactory::makeMisc(SimRandom& rng) {
  SceneObject o;
  o.object_class = ObjectClass::Misc;
  o.albedo_scale = static_cast<float>(rng.uniform(0.6, 1.4));
  if (rng.bernoulli(0.5)) {
    // Small trailer.
    const float L = static_cast<float>(rng.uniform(2.0, 3.2)),
                W = static_cast<float>(rng.uniform(1.3, 1.8));
    const float H = static_cast<float>(rng.uniform(0.9, 1.6));
    o.mesh.addBox(Eigen::Vector3f(-0.5f * L, -0.5f * W, 0.35f),
                  Eigen::Vector3f(0.5f * L - 0.8f, 0.5f * W, H), MaterialId::CarPaint);
    addLimb(o.mesh, Eigen::Vector3f(0.5f * L - 0.8f, 0, 0.45f), Eigen::Vector3f(0.5f * L, 0, 0.4f),
            0.04f, 0.04f, MaterialId::PoleMetal, 5);
    addWheel(o.mesh, -0.1f, -0.5f * W - 0.01f, 0.28f, 0.18f);
    addWheel(o.mesh, -0.1f, 0.5f * W - 0.17f, 0.28f, 0.18f);
  } else {
    // Large waste container / skip.
    const float L = static_cast<float>(rng.uniform(1.6, 3.5)),
                W = static_cast<float>(rng.uniform(1.0, 1.8));
    const float H = static_cast<float>(rng.uniform(1.0, 1.6));
    o.mesh.addBox(Eigen::Vector3f(-0.5f * L, -0.5f * W, 0.08f),
                  Eigen::Vector3f(0.5f * L, 0.5f * W, H), MaterialId::PoleMetal);
    for (float x : {-0.4f * L, 0.4f * L})
      o.mesh.addBox(Eigen::Vector3f(x - 0.06f, -0.5f * W, 0.0f),
                    Eigen::Vector3f(x + 0.06f, 0.5f * W, 0.08f), MaterialId::PoleMetal);
  }
  return grounded(std::move(o));
}

SceneObject ObjectFactory::makeRandom(ObjectClass c, SimRandom& rng) {
  switch (c) {
    case ObjectClass::Car:
    case ObjectClass::Van:
    case ObjectClass::Truck:
      return makeVehicle(randomVehicleShape(c, rng));
    case ObjectClass::Pedestrian:
      return makePerson(randomPersonShape(rng, false));
    case ObjectClass::PersonSitting:
      return makePerson(randomPersonShape(rng, true));
    case ObjectClass::Cyclist: {
      PersonShape p = randomPersonShape(rng, false);
      return makeCyclist(p, static_cast<float>(rng.uniform(1.6, 1.9)));
    }
    case ObjectClass::Misc:
      return makeMisc(rng);
    case ObjectClass::Background:
      break;
  }
  return makeTrashBin(rng);
}

SceneObject ObjectFactory::makeTree(SimRandom& rng) {
  SceneObject o;
  o.albedo_scale = static_cast<float>(rng.uniform(0.7, 1.3));
  const float trunk_h = static_cast<float>(rng.uniform(1.6, 3.2));
  const float trunk_r = static_cast<float>(rng.uniform(0.08, 0.25));
  o.mesh.addFrustum(trunk_r * 1.2f, trunk_r * 0.8f, trunk_h + 0.8f, 8, MaterialId::Bark);
  const float crown = static_cast<float>(rng.uniform(1.2, 2.8));
  const int blobs = rng.uniformInt(2, 4);
  for (int i = 0; i < blobs; ++i) {
    const float r = crown * static_cast<float>(rng.uniform(0.55, 1.0));
    const Eigen::Vector3f c(static_cast<float>(rng.uniform(-0.5, 0.5)) * crown,
                            static_cast<float>(rng.uniform(-0.5, 0.5)) * crown,
                            trunk_h + r * static_cast<float>(rng.uniform(0.6, 1.2)));
    o.mesh.addEllipsoid(Eigen::Vector3f(r, r * static_cast<float>(rng.uniform(0.8, 1.2)),
                                        r * static_cast<float>(rng.uniform(0.7, 1.1))),
                        7, 10, MaterialId::Foliage, at(c.x(), c.y(), c.z()), &rng, 0.3f);
  }
  return o;
}

SceneObject ObjectFactory::makeBush(SimRandom& rng) {
  SceneObject o;
  o.albedo_scale = static_cast<float>(rng.uniform(0.7, 1.3));
  const int blobs = rng.uniformInt(1, 3);
  const float len = static_cast<float>(rng.uniform(0.6, 3.0));
  for (int i = 0; i < blobs; ++i) {
    const float h = static_cast<float>(rng.uniform(0.35, 0.75));
    const float x = blobs == 1 ? 0.0f : len * (static_cast<float>(i) / (blobs - 1) - 0.5f);
    o.mesh.addEllipsoid(Eigen::Vector3f(static_cast<float>(rng.uniform(0.4, 0.9)),
                                        static_cast<float>(rng.uniform(0.4, 0.8)), h),
                        5, 8, MaterialId::Foliage, at(x, 0.0f, h * 0.85f), &rng, 0.3f);
  }
  return o;
}

SceneObject ObjectFactory::makeHedge(float length, SimRandom& rng) {
  SceneObject o;
  o.albedo_scale = static_cast<float>(rng.uniform(0.7, 1.3));
  const float h = static_cast<float>(rng.uniform(0.8, 2.2));
  const float d = static_cast<float>(rng.uniform(0.35, 0.6));
  for (float x = -0.5f * length + 0.5f; x < 0.5f * length - 0.3f;
       x += static_cast<float>(rng.uniform(0.7, 1.2))) {
    const float hh = 0.5f * h * static_cast<float>(rng.uniform(0.85, 1.1));
    o.mesh.addEllipsoid(Eigen::Vector3f(static_cast<float>(rng.uniform(0.5, 0.8)), d, hh), 5, 8,
                        MaterialId::Foliage, at(x, 0.0f, hh), &rng, 0.3f);
  }
  return o;
}

SceneObject ObjectFactory::makePole(SimRandom& rng) {
  SceneObject o;
  const float h = static_cast<float>(rng.uniform(4.0, 9.0));
  const float r = static_cast<float>(rng.uniform(0.06, 0.15));
  o.mesh.addFrustum(r, r * 0.7f, h, 8, MaterialId::PoleMetal);
  if (rng.bernoulli(0.6)) {  // street light arm and lamp
    const float arm = static_cast<float>(rng.uniform(0.8, 2.0));
    addLimb(o.mesh, Eigen::Vector3f(0, 0, h - 0.1f), Eigen::Vector3f(0, arm, h + 0.1f), 0.04f,
            0.04f, MaterialId::PoleMetal, 5);
    o.mesh.addBox(Eigen::Vector3f(-0.15f, arm - 0.3f, h - 0.05f),
                  Eigen::Vector3f(0.15f, arm + 0.1f, h + 0.12f), MaterialId::PoleMetal);
  }
  return o;
}

namespace {
/// A sign plate of half-size s whose top is at height top, on the +x face of a post: square
/// (or rectangular) or round.
void addSignPlate(TriangleMesh& m, float s, float top, SimRandom& rng) {
  if (rng.bernoulli(0.5)) {
    const float hw = s * static_cast<float>(rng.uniform(1.0, 1.6));
    m.addBox(Eigen::Vector3f(0.03f, -hw, top - 2 * s), Eigen::Vector3f(0.05f, hw, top),
             MaterialId::SignFace);
  } else {
    Eigen::Affine3f pose = at(0.04f, 0.0f, top - s);
    pose.rotate(Eigen::AngleAxisf(kPiF / 2, Eigen::Vector3f::UnitY()));
    m.addCylinder(s, 0.02f, 12, MaterialId::SignFace, pose);
  }
}
}  // namespace

SceneObject ObjectFactory::makeSign(SimRandom& rng) {
  SceneObject o;
  // 40 % of the posts carry two or three plates stacked (KITTI's crossings: priority sign with
  // street names and supplementary plates), and are a little taller.
  const int plates = rng.bernoulli(0.4) ? rng.uniformInt(2, 3) : 1;
  const float h = static_cast<float>(rng.uniform(2.0, 2.8)) + 0.3f * (plates - 1);
  o.mesh.addCylinder(plates > 1 ? 0.04f : 0.03f, h, 6, MaterialId::PoleMetal);
  float top = h;
  for (int i = 0; i < plates; ++i) {
    const float s = static_cast<float>(rng.uniform(0.2, 0.4));
    addSignPlate(o.mesh, s, top, rng);
    top -= 2 * s + 0.05f;
  }
  return o;
}

SceneObject ObjectFactory::makeTrafficLight(SimRandom& rng) {
  SceneObject o;
  const float h = static_cast<float>(rng.uniform(3.0, 4.5));
  const float r = static_cast<float>(rng.uniform(0.05, 0.08));
  o.mesh.addCylinder(r, h, 8, MaterialId::PoleMetal);
  // Main signal head (three lights) at the top, facing +x, with a back plate.
  const float hw = static_cast<float>(rng.uniform(0.13, 0.18));
  const float hh = static_cast<float>(rng.uniform(0.75, 1.0));
  o.mesh.addBox(Eigen::Vector3f(r, -hw, h - hh), Eigen::Vector3f(r + 0.25f, hw, h),
                MaterialId::PoleMetal);
  if (rng.bernoulli(0.5))
    o.mesh.addBox(Eigen::Vector3f(r - 0.02f, -hw - 0.12f, h - hh - 0.1f),
                  Eigen::Vector3f(r, hw + 0.12f, h + 0.1f), MaterialId::SignFace);
  // Pedestrian signal (two lights) lower down, often facing across the road.
  if (rng.bernoulli(0.6)) {
    const float top = static_cast<float>(rng.uniform(2.1, 2.6));
    o.mesh.addBox(Eigen::Vector3f(-0.14f, r, top - 0.55f), Eigen::Vector3f(0.14f, r + 0.22f, top),
                  MaterialId::PoleMetal);
  }
  // Push-button box at hand height.
  if (rng.bernoulli(0.7))
    o.mesh.addBox(Eigen::Vector3f(-0.06f, -r - 0.1f, 1.0f), Eigen::Vector3f(0.06f, -r, 1.3f),
                  MaterialId::PoleMetal);
  // A sign or street-name plate under the head.
  if (rng.bernoulli(0.4)) addSignPlate(o.mesh, 0.2f, h - hh - 0.15f, rng);
  return o;
}

SceneObject ObjectFactory::makeCabinet(SimRandom& rng) {
  SceneObject o;
  o.albedo_scale = static_cast<float>(rng.uniform(0.6, 1.6));
  const float w = static_cast<float>(rng.uniform(0.4, 0.9));
  const float d = static_cast<float>(rng.uniform(0.25, 0.45));
  const float h = static_cast<float>(rng.uniform(0.9, 1.6));
  o.mesh.addBox(Eigen::Vector3f(-0.5f * d, -0.5f * w, 0.0f), Eigen::Vector3f(0.5f * d, 0.5f * w, h),
                rng.bernoulli(0.5) ? MaterialId::PoleMetal : MaterialId::Wall);
  return o;
}

SceneObject ObjectFactory::makeDelineator(SimRandom& rng) {
  SceneObject o;
  const float w = static_cast<float>(rng.uniform(0.2, 0.32));
  const float h = static_cast<float>(rng.uniform(0.9, 1.3));
  o.mesh.addBox(Eigen::Vector3f(-0.15f, -0.25f, 0.0f), Eigen::Vector3f(0.15f, 0.25f, 0.08f),
                MaterialId::PoleMetal);  // foot
  o.mesh.addBox(Eigen::Vector3f(-0.03f, -0.5f * w, 0.08f), Eigen::Vector3f(0.03f, 0.5f * w, h),
                MaterialId::SignFace);  // red-and-white retro-reflective board
  return o;
}

SceneObject ObjectFactory::makeBollard(SimRandom& rng) {
  SceneObject o;
  const float h = static_cast<float>(rng.uniform(0.75, 1.1));
  const float r = static_cast<float>(rng.uniform(0.05, 0.1));
  o.mesh.addCylinder(r, h, 8, MaterialId::PoleMetal);
  if (rng.bernoulli(0.5))
    o.mesh.addCylinder(r * 1.05f, 0.08f, 8, MaterialId::SignFace, at(0, 0, h - 0.15f));
  return o;
}

SceneObject ObjectFactory::makeTrashBin(SimRandom& rng) {
  SceneObject o;
  o.albedo_scale = static_cast<float>(rng.uniform(0.5, 1.5));
  if (rng.bernoulli(0.5)) {  // wheelie bin
    const float w = static_cast<float>(rng.uniform(0.5, 0.75)),
                d = static_cast<float>(rng.uniform(0.55, 0.8));
    const float h = static_cast<float>(rng.uniform(0.95, 1.1));
    o.mesh.addBox(Eigen::Vector3f(-0.5f * d, -0.5f * w, 0.05f),
                  Eigen::Vector3f(0.5f * d, 0.5f * w, h), MaterialId::PoleMetal);
    o.mesh.addBox(Eigen::Vector3f(-0.5f * d - 0.03f, -0.5f * w - 0.02f, h),
                  Eigen::Vector3f(0.5f * d + 0.03f, 0.5f * w + 0.02f, h + 0.05f),
                  MaterialId::PoleMetal);
  } else {  // round street bin on a post
    const float r = static_cast<float>(rng.uniform(0.2, 0.3));
    o.mesh.addCylinder(0.04f, 0.4f, 6, MaterialId::PoleMetal);
    o.mesh.addCylinder(r, static_cast<float>(rng.uniform(0.5, 0.7)), 10, MaterialId::PoleMetal,
                       at(0, 0, 0.35f));
  }
  return o;
}

SceneObject ObjectFactory::makeFence(float length, SimRandom& rng) {
  SceneObject o;
  const float h = static_cast<float>(rng.uniform(0.9, 2.0));
  const bool solid = rng.bernoulli(0.4);
  const float post_gap = static_cast<float>(rng.uniform(1.8, 3.0));
  const int posts = std::max(2, static_cast<int>(length / post_gap) + 1);
  for (int i = 0; i < posts; ++i) {
    const float x = -0.5f * length + length * static_cast<float>(i) / (posts - 1);
    o.mesh.addBox(Eigen::Vector3f(x - 0.04f, -0.04f, 0.0f), Eigen::Vector3f(x + 0.04f, 0.04f, h),
                  MaterialId::Fence);
  }
  if (solid) {
    o.mesh.addBox(Eigen::Vector3f(-0.5f * length, -0.02f, 0.05f),
                  Eigen::Vector3f(0.5f * length, 0.02f, h - 0.05f), MaterialId::Fence);
  } else {
    const int rails = rng.uniformInt(2, 4);
    for (int i = 0; i < rails; ++i) {
      const float z = h * (0.2f + 0.75f * static_cast<float>(i) / std::max(1, rails - 1));
      o.mesh.addBox(Eigen::Vector3f(-0.5f * length, -0.02f, z - 0.03f),
                    Eigen::Vector3f(0.5f * length, 0.02f, z + 0.03f), MaterialId::Fence);
    }
  }
  return o;
}

SceneObject ObjectFactory::makeBuilding(float length, float depth, float height, SimRandom& rng) {
  SceneObject o;
  o.albedo_scale = static_cast<float>(rng.uniform(0.8, 1.25));
  // Facade faces -y (towards the street when placed with yaw 0 on the left side of the road).
  o.mesh.addBox(Eigen::Vector3f(-0.5f * length, 0.0f, 0.0f),
                Eigen::Vector3f(0.5f * length, depth, height), MaterialId::Building);
  // Windows (slightly proud of the facade) and a plinth.
  const float floor_h = static_cast<float>(rng.uniform(2.8, 3.4));
  const float win_w = static_cast<float>(rng.uniform(0.8, 1.6));
  const float pitch = win_w + static_cast<float>(rng.uniform(0.8, 2.0));
  for (float z = floor_h * 0.35f + (rng.bernoulli(0.5) ? 0.0f : floor_h); z + 1.3f < height;
       z += floor_h)
    for (float x = -0.5f * length + pitch * 0.5f; x + win_w < 0.5f * length; x += pitch)
      o.mesh.addQuad(Eigen::Vector3f(x, -0.01f, z), Eigen::Vector3f(x + win_w, -0.01f, z),
                     Eigen::Vector3f(x + win_w, -0.01f, z + 1.3f),
                     Eigen::Vector3f(x, -0.01f, z + 1.3f), MaterialId::Window);
  if (rng.bernoulli(0.4))
    o.mesh.addBox(Eigen::Vector3f(-0.5f * length, -0.15f, 0.0f),
                  Eigen::Vector3f(0.5f * length, 0.0f, 0.6f), MaterialId::Wall);
  return o;
}

}  // namespace pcl_vote3deep
