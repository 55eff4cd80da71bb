// SceneGenerator: random but reproducible street scenes.
//
// Frame of reference: the recording car's velodyne frame (x forward along the road, y left,
// z up; ground at z = -mount height).  Right-hand traffic: the car drives in the right-most
// lane of its direction.  Street cross-section (y, from the right): buildings / fences /
// parking lot, sidewalk (raised by the curb height), optional parking lane, lanes, and the same
// mirrored on the left.  A crossing adds a perpendicular road with its own sidewalks.
#include "pcl_vote3deep/simulation/scene_generator.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "pcl_vote3deep/geometry/angle.h"
#include "pcl_vote3deep/simulation/object_factory.h"
#include "pcl_vote3deep/simulation/sim_random.h"

namespace pcl_vote3deep {

namespace {

constexpr float kFar = 150.0f;       // ground extends to +-150 m (beyond the 120 m range)
constexpr float kBackdrop = 115.0f;  // backdrop objects within this range of the sensor

struct Rect {  // axis-aligned region in x-y (velodyne), z = height of its surface
  float x0, x1, y0, y1, z;
  float area() const { return (x1 - x0) * (y1 - y0); }
};

struct Lane {  // a driving lane: a line along x (or along y for the cross road)
  bool along_x;
  float c;       // y (along x) or x (along y) of the centre line
  float dir;     // +1 / -1 direction of travel
  float lo, hi;  // extent along the lane
  float width;
};

struct Slot {  // a parking-lot slot: centre and heading
  float x, y, yaw;
};

// Separating-axis test of two boxes' ground footprints.
bool footprintsOverlap(const OrientedBox& a, const OrientedBox& b, float margin) {
  const Eigen::Vector2f ca = a.bottom_center.head<2>(), cb = b.bottom_center.head<2>();
  const Eigen::Vector2f ax[4] = {{std::cos(a.yaw), std::sin(a.yaw)},
                                 {-std::sin(a.yaw), std::cos(a.yaw)},
                                 {std::cos(b.yaw), std::sin(b.yaw)},
                                 {-std::sin(b.yaw), std::cos(b.yaw)}};
  const float ha[2] = {0.5f * a.length + margin, 0.5f * a.width + margin};
  const float hb[2] = {0.5f * b.length, 0.5f * b.width};
  const Eigen::Vector2f d = cb - ca;
  for (const auto& n : ax) {
    const float ra = ha[0] * std::abs(n.dot(ax[0])) + ha[1] * std::abs(n.dot(ax[1]));
    const float rb = hb[0] * std::abs(n.dot(ax[2])) + hb[1] * std::abs(n.dot(ax[3]));
    if (std::abs(n.dot(d)) > ra + rb) return false;
  }
  return true;
}

bool isSolid(const OrientedBox& b) { return b.height >= 0.3f; }

class Builder {
 public:
  Builder(const SceneParameters& p, float mount_height, std::uint64_t seed, int frame)
      : p_(p),
        rng_(seed, static_cast<std::uint64_t>(frame), 0x5343454E45ull /* "SCENE" */),
        gz_(-mount_height) {
    auto clipped = [&](double sigma) { return std::clamp(rng_.normal(), -2.0, 2.0) * sigma; };
    gz_ -= static_cast<float>(clipped(p.mount_height_sigma));
    scene_.sensor_roll = static_cast<float>(clipped(p.sensor_tilt_sigma_deg * kPiF / 180.0));
    scene_.sensor_pitch = static_cast<float>(clipped(p.sensor_tilt_sigma_deg * kPiF / 180.0));
    scene_.seed = seed;
    scene_.frame = frame;
    scene_.ground_z = gz_;
  }

  Scene build() {
    addEgoVehicle();
    chooseLayout();
    buildGround();
    buildSides();
    placeRoadUsers();
    return std::move(scene_);
  }

 private:
  // ---- bookkeeping -------------------------------------------------------------------
  int add(SceneObject o) {
    const OrientedBox b = o.labelBox();
    scene_.objects.push_back(std::move(o));
    boxes_.push_back(b);
    return static_cast<int>(scene_.objects.size()) - 1;
  }
  bool free(const OrientedBox& b, float margin) const {
    // Keep the recording car's own footprint clear.
    OrientedBox ego;
    ego.bottom_center = Eigen::Vector3f(-0.5f, 0.0f, gz_);
    ego.length = 6.0f;
    ego.width = 2.6f;
    ego.height = 1.5f;
    if (footprintsOverlap(ego, b, 0.0f)) return false;
    for (const auto& o : boxes_)
      if (isSolid(o) && footprintsOverlap(o, b, margin)) return false;
    return true;
  }
  // Places o at (x, y, z) with yaw if free; returns success.
  bool tryPlace(SceneObject& o, float x, float y, float z, float yaw, float margin) {
    o.position = Eigen::Vector3f(x, y, z);
    o.yaw = yaw;
    const OrientedBox b = o.labelBox();
    if (!free(b, margin)) return false;
    add(std::move(o));
    return true;
  }
  float jitter(float deg) { return static_cast<float>(rng_.normal()) * deg * kPiF / 180.0f; }
  /// With probability p, a turn of lo..hi degrees either way (else 0): the vehicles that do not
  /// follow the road axes (the real frames' cars: 11 of 32 more than 9 degrees off them).
  float turn(float p, float lo, float hi) {
    if (!rng_.bernoulli(p)) return 0.0f;
    const float deg = static_cast<float>(rng_.uniform(lo, hi));
    return (rng_.bernoulli(0.5) ? deg : -deg) * kPiF / 180.0f;
  }

  // The recording car's roof around the sensor rack: it absorbs the lowest lasers towards the
  // rear (the real sample's lowest rings lose 15-40% of their firings, mostly behind the car).
  void addEgoVehicle() {
    SceneObject ego;
    ego.mesh.addBox(Eigen::Vector3f(-1.0f, -0.55f, -1.35f), Eigen::Vector3f(0.6f, 0.55f, -0.35f),
                    MaterialId::Absorber);
    add(std::move(ego));
  }

  // ---- layout ------------------------------------------------------------------------
  void chooseLayout() {
    const LayoutMix& m = p_.layout_mix;
    const double u = rng_.uniform() * (m.straight + m.crossing + m.parking_rows);
    scene_.layout = u < m.straight ? RoadLayout::Straight
                                   : (u < m.straight + m.crossing ? RoadLayout::Crossing
                                                                  : RoadLayout::ParkingRows);
    lanes_ = rng_.uniformInt(1, 2);
    lane_w_ = static_cast<float>(rng_.uniform(3.0, 3.6));
    park_r_ = rng_.bernoulli(0.6) ? static_cast<float>(rng_.uniform(2.0, 2.5)) : 0.0f;
    park_l_ = rng_.bernoulli(0.6) ? static_cast<float>(rng_.uniform(2.0, 2.5)) : 0.0f;
    y_right_ = -(0.5f * lane_w_ + (lanes_ - 1) * lane_w_ + park_r_);
    y_left_ = y_right_ + park_r_ + 2 * lanes_ * lane_w_ + park_l_;
    curb_ = static_cast<float>(rng_.uniform(0.10, 0.16));
    sw_r_ = static_cast<float>(rng_.uniform(1.8, 4.5));
    sw_l_ = static_cast<float>(rng_.uniform(1.8, 4.5));
    E_ = p_.extent;
    flat_ = 18.0f;
    for (int i = 0; i < 2; ++i) {
      slope_[i] =
          static_cast<float>(std::clamp(rng_.normal(0.02, p_.terrain_slope_sigma), -0.12, 0.2));
      hill_amp_[i] = static_cast<float>(rng_.uniform(0.0, p_.terrain_undulation));
      hill_fx_[i] = static_cast<float>(rng_.uniform(0.02, 0.08));
      hill_fy_[i] = static_cast<float>(rng_.uniform(0.03, 0.1));
      hill_ph_[i] = static_cast<float>(rng_.uniform(0.0, 2.0 * kPiF));
    }
    if (scene_.layout == RoadLayout::Crossing) {
      xc_ = static_cast<float>(rng_.uniform(12.0, 45.0)) * (rng_.bernoulli(0.8) ? 1.0f : -1.0f);
      lanes_c_ = rng_.uniformInt(1, 2);
      wc_ = 2 * lanes_c_ * lane_w_;
      swc_ = static_cast<float>(rng_.uniform(2.0, 4.0));
    }
    for (int i = 0; i < lanes_; ++i) {
      lanes_list_.push_back(
          {true, y_right_ + park_r_ + (i + 0.5f) * lane_w_, 1.0f, -E_, E_, lane_w_});
      lanes_list_.push_back(
          {true, y_left_ - park_l_ - (i + 0.5f) * lane_w_, -1.0f, -E_, E_, lane_w_});
    }
    if (scene_.layout == RoadLayout::Crossing) {
      for (int i = 0; i < lanes_c_; ++i) {
        lanes_list_.push_back(
            {false, xc_ + 0.5f * wc_ - (i + 0.5f) * lane_w_, 1.0f, y_left_ + 1, E_, lane_w_});
        lanes_list_.push_back(
            {false, xc_ - 0.5f * wc_ + (i + 0.5f) * lane_w_, -1.0f, -E_, y_right_ - 1, lane_w_});
      }
    }
  }

  // x-intervals of the main street's side strips (interrupted by the crossing).
  std::vector<std::pair<float, float>> sideIntervals(float lo, float hi) const {
    if (scene_.layout != RoadLayout::Crossing) return {{lo, hi}};
    const float a = xc_ - 0.5f * wc_, b = xc_ + 0.5f * wc_;
    std::vector<std::pair<float, float>> v;
    if (a > lo) v.push_back({lo, std::min(a, hi)});
    if (b < hi) v.push_back({std::max(b, lo), hi});
    return v;
  }

  void addSlab(const Rect& r, float thickness, MaterialId top, MaterialId side) {
    SceneObject o;
    if (thickness > 0.0f)
      o.mesh.addBox(Eigen::Vector3f(r.x0, r.y0, r.z - thickness),
                    Eigen::Vector3f(r.x1, r.y1, r.z - 0.002f), side);
    o.mesh.addQuad(Eigen::Vector3f(r.x0, r.y0, r.z), Eigen::Vector3f(r.x1, r.y0, r.z),
                   Eigen::Vector3f(r.x1, r.y1, r.z), Eigen::Vector3f(r.x0, r.y1, r.z), top);
    add(std::move(o));
  }

  void buildGround() {
    const float gz = gz_;
    // Road surface (whole width, far extent) and lane markings.
    {
      SceneObject road;
      auto quad = [&](float x0, float x1, float y0, float y1, float z, MaterialId m) {
        road.mesh.addQuad(Eigen::Vector3f(x0, y0, z), Eigen::Vector3f(x1, y0, z),
                          Eigen::Vector3f(x1, y1, z), Eigen::Vector3f(x0, y1, z), m);
      };
      quad(-kFar, kFar, y_right_, y_left_, gz, MaterialId::Asphalt);
      if (scene_.layout == RoadLayout::Crossing) {
        quad(xc_ - 0.5f * wc_, xc_ + 0.5f * wc_, y_left_, kFar, gz, MaterialId::Asphalt);
        quad(xc_ - 0.5f * wc_, xc_ + 0.5f * wc_, -kFar, y_right_, gz, MaterialId::Asphalt);
      }
      const float yc = y_right_ + park_r_ + lanes_ * lane_w_;  // centre line
      for (float x = -E_; x < E_; x += 9.0f) {
        if (scene_.layout == RoadLayout::Crossing && std::abs(x - xc_) < 0.5f * wc_ + 3.0f)
          continue;
        quad(x, x + 3.0f, yc - 0.06f, yc + 0.06f, gz + 0.003f, MaterialId::RoadMarking);
        for (int i = 1; i < lanes_; ++i) {
          quad(x, x + 3.0f, yc - i * lane_w_ - 0.06f, yc - i * lane_w_ + 0.06f, gz + 0.003f,
               MaterialId::RoadMarking);
          quad(x, x + 3.0f, yc + i * lane_w_ - 0.06f, yc + i * lane_w_ + 0.06f, gz + 0.003f,
               MaterialId::RoadMarking);
        }
      }
      if (scene_.layout == RoadLayout::Crossing)  // zebra crossing before the junction
        for (float y = y_right_ + 0.5f; y + 0.5f < y_left_; y += 1.0f)
          quad(xc_ - 0.5f * wc_ - 4.0f, xc_ - 0.5f * wc_ - 1.0f, y, y + 0.5f, gz + 0.003f,
               MaterialId::RoadMarking);
      road.albedo_scale = static_cast<float>(rng_.uniform(0.55, 1.15));  // worn / new asphalt
      add(std::move(road));
    }
    // Sidewalks along the main street (raised by the curb), and the verge behind them.
    for (const auto& [a, b] : sideIntervals(-kFar, kFar)) {
      addSlab({a, b, y_right_ - sw_r_, y_right_, gz + curb_}, curb_, MaterialId::Sidewalk,
              MaterialId::Curb);
      addSlab({a, b, y_left_, y_left_ + sw_l_, gz + curb_}, curb_, MaterialId::Sidewalk,
              MaterialId::Curb);
      sidewalks_.push_back({a, b, y_right_ - sw_r_, y_right_, gz + curb_});
      sidewalks_.push_back({a, b, y_left_, y_left_ + sw_l_, gz + curb_});
    }
    if (scene_.layout == RoadLayout::Crossing) {
      const float a = xc_ - 0.5f * wc_, b = xc_ + 0.5f * wc_;
      for (float s : {-1.0f, 1.0f}) {
        const float y0 = s > 0 ? y_left_ + sw_l_ : -kFar, y1 = s > 0 ? kFar : y_right_ - sw_r_;
        addSlab({a - swc_, a, y0, y1, gz + curb_}, curb_, MaterialId::Sidewalk, MaterialId::Curb);
        addSlab({b, b + swc_, y0, y1, gz + curb_}, curb_, MaterialId::Sidewalk, MaterialId::Curb);
        sidewalks_.push_back({a - swc_, a, std::max(y0, -E_), std::min(y1, E_), gz + curb_});
        sidewalks_.push_back({b, b + swc_, std::max(y0, -E_), std::min(y1, E_), gz + curb_});
      }
    }
    // Verge / yards behind the sidewalks: ground at curb height up to flat_ metres behind
    // the sidewalk (where the street-side blocks stand), then terrain that rises or falls
    // (terrainHeight): a height field of quads, finer near the street.
    {
      SceneObject verge;
      auto strip = [&](float x0, float x1, int side) {
        if (x1 <= x0) return;
        const float y_back = side > 0 ? y_left_ + sw_l_ : y_right_ - sw_r_;
        std::vector<float> ds = {0.0f, flat_};
        for (float d = flat_ + 2.0f; d < kFar; d += d < 60.0f ? 2.0f : 5.0f) ds.push_back(d);
        ds.push_back(kFar);
        std::vector<float> xs;
        for (float x = x0; x < x1; x += 4.0f) xs.push_back(x);
        xs.push_back(x1);
        for (std::size_t i = 0; i + 1 < ds.size(); ++i)
          for (std::size_t k = 0; k + 1 < xs.size(); ++k) {
            if (i == 0 && k > 0) continue;  // the flat strip is one quad
            const float xa = xs[k], xb = i == 0 ? x1 : xs[k + 1];
            auto v = [&](float x, float d) {
              return Eigen::Vector3f(x, y_back + side * d, gz + curb_ + terrainHeight(side, x, d));
            };
            if (side > 0)
              verge.mesh.addQuad(v(xa, ds[i]), v(xb, ds[i]), v(xb, ds[i + 1]), v(xa, ds[i + 1]),
                                 MaterialId::Grass);
            else
              verge.mesh.addQuad(v(xa, ds[i + 1]), v(xb, ds[i + 1]), v(xb, ds[i]), v(xa, ds[i]),
                                 MaterialId::Grass);
          }
      };
      if (scene_.layout == RoadLayout::Crossing) {
        const float a = xc_ - 0.5f * wc_ - swc_, b = xc_ + 0.5f * wc_ + swc_;
        for (auto [x0, x1] : std::array<std::pair<float, float>, 2>{{{-kFar, a}, {b, kFar}}})
          for (int side : {-1, 1}) strip(x0, x1, side);
      } else {
        for (int side : {-1, 1}) strip(-kFar, kFar, side);
      }
      // Ground, not an obstacle: its (hilly) bounds must not block placements.
      add(std::move(verge));
      boxes_.back().height = 0.0f;
    }
  }

  // Terrain height above the curb level at x, d metres behind the back of the sidewalk of
  // side: 0 within flat_, then a per-side slope plus gentle undulations (hills, embankments,
  // dips), blended to 0 next to a crossing road.
  float terrainHeight(int side, float x, float d) const {
    if (d <= flat_) return 0.0f;
    const int i = side > 0 ? 1 : 0;
    const float e = d - flat_;
    float h = slope_[i] * e + hill_amp_[i] * std::min(1.0f, e / 15.0f) *
                                  std::sin(x * hill_fx_[i] + hill_ph_[i]) *
                                  std::sin(e * hill_fy_[i] + 0.5f);
    if (scene_.layout == RoadLayout::Crossing)
      h *= std::clamp((std::abs(x - xc_) - 0.5f * wc_ - swc_) / 15.0f, 0.0f, 1.0f);
    return h;
  }
  float groundAt(int side, float x, float d) const {
    return gz_ + curb_ + terrainHeight(side, x, d);
  }

  // ---- street sides: buildings, fences, parking rows, clutter, trees -------------------
  // Traffic lights at the four corners of a crossing (KITTI's crossings carry signal posts,
  // controller cabinets and several signs: the pedestrian false alarms on real frames).
  void placeCrossingSignals() {
    if (scene_.layout != RoadLayout::Crossing) return;
    const float a = xc_ - 0.5f * wc_, b = xc_ + 0.5f * wc_;
    for (float cx : {a - 0.6f, b + 0.6f})
      for (int side = -1; side <= 1; side += 2) {
        const float cy = side > 0 ? y_left_ + 0.5f : y_right_ - 0.5f;
        const float z = gz_ + curb_;
        const float away = cx < xc_ ? -1.0f : 1.0f;  // along the sidewalk, off the crossing
        if (rng_.bernoulli(0.85)) {
          SceneObject o = ObjectFactory::makeTrafficLight(rng_);
          // The head faces the oncoming traffic of the street it guards.
          tryPlace(o, cx + static_cast<float>(rng_.uniform(-0.3, 0.3)), cy, z,
                   (away < 0 ? kPiF : 0.0f) + jitter(10.0f), 0.2f);
        }
        if (rng_.bernoulli(0.5)) {
          SceneObject o = ObjectFactory::makeSign(rng_);
          tryPlace(o, cx + away * static_cast<float>(rng_.uniform(0.8, 3.0)),
                   cy + side * static_cast<float>(rng_.uniform(0.0, 0.5)), z,
                   static_cast<float>(rng_.uniform(0, 2 * kPiF)), 0.2f);
        }
        if (rng_.bernoulli(0.3)) {
          SceneObject o = ObjectFactory::makeCabinet(rng_);
          tryPlace(o, cx + away * static_cast<float>(rng_.uniform(2.0, 5.0)),
                   cy + side * static_cast<float>(rng_.uniform(0.8, 1.8)), z,
                   side > 0 ? 0.0f : kPiF, 0.2f);
        }
      }
  }

  void buildSides() {
    placeCrossingSignals();
    const bool parking = scene_.layout == RoadLayout::ParkingRows;
    const int parking_side = rng_.bernoulli(0.5) ? 1 : -1;
    for (int side = -1; side <= 1; side += 2) {
      const float y_back = side > 0 ? y_left_ + sw_l_ : y_right_ - sw_r_;  // back of sidewalk
      for (const auto& [a, b] : sideIntervals(-E_, E_)) {
        if (parking && side == parking_side) {
          buildParkingLot(a, b, y_back, side);
          continue;
        }
        float x = a + static_cast<float>(rng_.uniform(0.0, 4.0));
        while (x < b - 4.0f) {
          const float len = std::min(b - x, static_cast<float>(rng_.uniform(8.0, 30.0)));
          const double u = rng_.uniform();
          const float setback =
              static_cast<float>(rng_.uniform(0.0, 3.0)) +
              (rng_.bernoulli(0.4) ? static_cast<float>(rng_.uniform(0.0, 6.0)) : 0.0f);
          const float rest = 1.0f - p_.building_probability;
          if (u >= p_.building_probability + (1.0f - p_.open_fraction) * rest) {
            // Open ground: a lawn or a field with scattered trees, bushes and low scrub.
            buildOpenBlock(x, len, y_back, side);
          } else if (u < p_.building_probability) {
            SceneObject bld =
                ObjectFactory::makeBuilding(len, static_cast<float>(rng_.uniform(8.0, 15.0)),
                                            static_cast<float>(rng_.uniform(4.0, 20.0)), rng_);
            bld.position = Eigen::Vector3f(x + 0.5f * len, y_back + side * setback, gz_ + curb_);
            bld.yaw = side > 0 ? 0.0f : kPiF;
            add(std::move(bld));
          } else if (u < p_.building_probability + 0.5f * (1.0f - p_.open_fraction) * rest) {
            SceneObject f = ObjectFactory::makeFence(len, rng_);
            f.position =
                Eigen::Vector3f(x + 0.5f * len, y_back + side * (0.3f + setback), gz_ + curb_);
            add(std::move(f));
            {  // a wall or building further back
              SceneObject w;
              w.mesh.addBox(Eigen::Vector3f(-0.5f * len, 0, 0),
                            Eigen::Vector3f(0.5f * len, static_cast<float>(rng_.uniform(0.3, 10.0)),
                                            static_cast<float>(rng_.uniform(2.0, 12.0))),
                            MaterialId::Wall);
              w.position = Eigen::Vector3f(
                  x + 0.5f * len, y_back + side * static_cast<float>(rng_.uniform(5.0, 15.0)),
                  gz_ + curb_);
              w.yaw = side > 0 ? 0.0f : kPiF;
              add(std::move(w));
            }
          } else {  // hedge / open yard with bushes and a house behind
            SceneObject bld =
                ObjectFactory::makeBuilding(len, static_cast<float>(rng_.uniform(8.0, 12.0)),
                                            static_cast<float>(rng_.uniform(4.0, 10.0)), rng_);
            bld.position = Eigen::Vector3f(
                x + 0.5f * len, y_back + side * static_cast<float>(rng_.uniform(5.0, 12.0)),
                gz_ + curb_);
            bld.yaw = side > 0 ? 0.0f : kPiF;
            add(std::move(bld));
            for (float bx = x; bx < x + len; bx += static_cast<float>(rng_.uniform(1.5, 4.0))) {
              SceneObject bush = ObjectFactory::makeBush(rng_);
              tryPlace(bush, bx, y_back + side * static_cast<float>(rng_.uniform(0.6, 2.5)),
                       gz_ + curb_, static_cast<float>(rng_.uniform(0, kPiF)), 0.0f);
            }
          }
          // Hedges line many front yards (and the sample's streets are lined with green).
          if (setback >= 1.0f && rng_.bernoulli(0.4)) {
            SceneObject hedge = ObjectFactory::makeHedge(len, rng_);
            hedge.position =
                Eigen::Vector3f(x + 0.5f * len, y_back + side * 0.5f * setback, gz_ + curb_);
            add(std::move(hedge));
          }
          x += len + static_cast<float>(rng_.uniform(0.0, 3.0));
        }
      }
    }
    buildBackdrop();
    // Clutter and trees on every sidewalk strip.
    for (const Rect& s : sidewalks_) {
      const bool along_x = (s.x1 - s.x0) > (s.y1 - s.y0);
      const float len = along_x ? s.x1 - s.x0 : s.y1 - s.y0;
      const float lo = along_x ? std::max(s.x0, -E_) : s.y0;
      const float hi = along_x ? std::min(s.x1, E_) : s.y1;
      if (hi <= lo) continue;
      const float eff = std::min(len, hi - lo);
      // Which long edge is the curb (next to the road)?
      const bool curb_at_low = along_x ? (s.y0 >= y_left_ - 0.01f) : (s.x0 >= xc_);
      auto place = [&](SceneObject o, float t, float from_curb, float margin) {
        const float w = along_x ? s.y1 - s.y0 : s.x1 - s.x0;
        from_curb = std::clamp(from_curb, 0.2f, std::max(0.2f, w - 0.2f));
        const float c =
            curb_at_low ? (along_x ? s.y0 : s.x0) + from_curb : (along_x ? s.y1 : s.x1) - from_curb;
        const float yaw = static_cast<float>(rng_.uniform(0, 2 * kPiF));
        if (along_x) return tryPlace(o, t, c, s.z, yaw, margin);
        return tryPlace(o, c, t, s.z, yaw, margin);
      };
      const int n_trees = poisson(p_.tree_density * eff / 10.0f);
      for (int i = 0; i < n_trees; ++i)
        place(ObjectFactory::makeTree(rng_), static_cast<float>(rng_.uniform(lo, hi)), 0.8f, 0.5f);
      const int n_clutter = poisson(p_.clutter_density * eff / 10.0f);
      for (int i = 0; i < n_clutter; ++i) {
        const float t = static_cast<float>(rng_.uniform(lo, hi));
        const double u = rng_.uniform();
        // Shares: poles 0.19, signs 0.18, traffic lights 0.05, cabinets 0.05, delineators 0.04,
        // bollards 0.19, bins 0.19, bushes 0.11.
        if (u < 0.19) {
          place(ObjectFactory::makePole(rng_), t, 0.4f, 0.3f);
        } else if (u < 0.37) {
          place(ObjectFactory::makeSign(rng_), t, 0.35f, 0.3f);
        } else if (u < 0.42) {
          place(ObjectFactory::makeTrafficLight(rng_), t, 0.4f, 0.3f);
        } else if (u < 0.47) {
          place(ObjectFactory::makeCabinet(rng_), t, static_cast<float>(rng_.uniform(0.5, 2.5)),
                0.2f);
        } else if (u < 0.51) {
          place(ObjectFactory::makeDelineator(rng_), t, 0.3f, 0.2f);
        } else if (u < 0.70) {  // a row of bollards along the curb
          const int k = rng_.uniformInt(1, 5);
          const float gap = static_cast<float>(rng_.uniform(1.2, 2.0));
          for (int j = 0; j < k; ++j)
            place(ObjectFactory::makeBollard(rng_), t + j * gap, 0.3f, 0.2f);
        } else if (u < 0.89) {
          place(ObjectFactory::makeTrashBin(rng_), t, static_cast<float>(rng_.uniform(0.4, 3.0)),
                0.2f);
        } else {
          place(ObjectFactory::makeBush(rng_), t, static_cast<float>(rng_.uniform(1.0, 3.0)), 0.2f);
        }
      }
    }
  }

  // Open ground behind the sidewalk: trees, bushes and low scrub scattered up to 16 m back.
  void buildOpenBlock(float x, float len, float y_back, int side) {
    const int n = poisson(len * p_.open_vegetation_density / 10.0f);
    for (int i = 0; i < n; ++i) {
      const float px = x + static_cast<float>(rng_.uniform(0.0, len));
      const float d = static_cast<float>(rng_.uniform(0.8, flat_ - 1.0f));
      SceneObject o =
          rng_.bernoulli(0.35) ? ObjectFactory::makeTree(rng_) : ObjectFactory::makeBush(rng_);
      tryPlace(o, px, y_back + side * d, gz_ + curb_, static_cast<float>(rng_.uniform(0, kPiF)),
               0.0f);
    }
  }

  // What lies beyond the street: tree lines, groves, houses and sheds on the terrain behind
  // the street-side blocks, out to ~110 m, so that the upper lasers return far as in KITTI.
  void buildBackdrop() {
    for (int side = -1; side <= 1; side += 2) {
      const float y_back = side > 0 ? y_left_ + sw_l_ : y_right_ - sw_r_;
      for (const auto& [a, b] : sideIntervals(-kBackdrop, kBackdrop)) {
        const int n = poisson((b - a) * p_.backdrop_density / 10.0f);
        for (int i = 0; i < n; ++i) {
          const float x = static_cast<float>(rng_.uniform(a, b));
          const float d = flat_ + 1.0f + static_cast<float>(rng_.uniform(0.0, 95.0));
          if (std::hypot(x, y_back + side * d) > kBackdrop) continue;
          const float z = groundAt(side, x, d) - 0.05f;
          const double u = rng_.uniform();
          SceneObject o;
          if (u < 0.55) {
            o = ObjectFactory::makeTree(rng_);
          } else if (u < 0.75) {
            o = ObjectFactory::makeHedge(static_cast<float>(rng_.uniform(4.0, 20.0)), rng_);
          } else {
            o = ObjectFactory::makeBuilding(static_cast<float>(rng_.uniform(6.0, 25.0)),
                                            static_cast<float>(rng_.uniform(6.0, 12.0)),
                                            static_cast<float>(rng_.uniform(3.0, 12.0)), rng_);
          }
          o.position = Eigen::Vector3f(x, y_back + side * d, z);
          o.yaw = (side > 0 ? 0.0f : kPiF) + (u < 0.75 ? 0.0f : jitter(15.0f));
          add(std::move(o));
        }
      }
    }
  }

  void buildParkingLot(float a, float b, float y_back, int side) {
    const float depth = static_cast<float>(rng_.uniform(12.0, 17.0));
    addSlab({a, b, side > 0 ? y_back : y_back - depth, side > 0 ? y_back + depth : y_back,
             gz_ + curb_ + 0.001f},
            0.0f, MaterialId::Asphalt, MaterialId::Asphalt);
    // Perpendicular bays, or angled ones (45 or 60 degrees to the aisle, KITTI's 002155): a
    // lot's cars then stand diagonally to the road (docs/simulation.md, headings).
    const double u = rng_.uniform();
    const float angle = u < 0.55 ? 0.5f * kPiF : (u < 0.8 ? 0.25f * kPiF : kPiF / 3.0f);
    const float pitch = static_cast<float>(rng_.uniform(2.4, 2.8)) / std::sin(angle);
    for (int row = 0; row < 2; ++row) {
      const float yc = y_back + side * (row == 0 ? 3.0f : depth - 3.0f);
      for (float x = a + 1.5f; x < b - 1.5f; x += pitch)
        slots_.push_back({x, yc, (row == 0 ? side : -side) * angle});
    }
    // A building or fence behind the lot.
    SceneObject bld = ObjectFactory::makeBuilding(
        b - a, 10.0f, static_cast<float>(rng_.uniform(4.0, 15.0)), rng_);
    bld.position = Eigen::Vector3f(0.5f * (a + b), y_back + side * (depth + 1.0f), gz_ + curb_);
    bld.yaw = side > 0 ? 0.0f : kPiF;
    add(std::move(bld));
  }

  int poisson(float mean) {
    int k = static_cast<int>(mean);
    if (rng_.bernoulli(mean - k)) ++k;
    return k;
  }

  // ---- road users --------------------------------------------------------------------
  ObjectClass sampleClass() {
    const ClassMix& m = p_.class_mix;
    const float w[7] = {m.car, m.van, m.truck, m.pedestrian, m.person_sitting, m.cyclist, m.misc};
    float total = 0;
    for (float v : w) total += v;
    float u = static_cast<float>(rng_.uniform()) * total;
    for (int i = 0; i < 7; ++i) {
      if (u < w[i]) return static_cast<ObjectClass>(i);
      u -= w[i];
    }
    return ObjectClass::Car;
  }

  // Position along a line: biased towards the front of the car (the camera's view).
  float alongPosition(float lo, float hi) {
    if (rng_.bernoulli(0.7)) {
      const float a = std::max(lo, 3.0f), b = std::min(hi, 55.0f);
      if (b > a) return static_cast<float>(rng_.uniform(a, b));
    }
    return static_cast<float>(rng_.uniform(lo, hi));
  }

  bool placeVehicle(SceneObject& o) {
    const float w = o.labelBox().width;
    const bool parked = rng_.bernoulli(p_.parked_fraction);
    if (parked && !slots_.empty() && rng_.bernoulli(0.7)) {
      const Slot& s = slots_[rng_.uniformInt(0, static_cast<int>(slots_.size()) - 1)];
      const float flip = rng_.bernoulli(0.3) ? kPiF : 0.0f;
      return tryPlace(o, s.x + static_cast<float>(rng_.uniform(-0.15, 0.15)), s.y,
                      gz_ + curb_ + 0.001f, s.yaw + flip + jitter(2.0f), 0.25f);
    }
    if (parked) {  // along the curb, in the parking lane or on the road edge
      const int side = rng_.bernoulli(0.5) ? 1 : -1;
      const float y = side > 0 ? y_left_ - 0.5f * w - static_cast<float>(rng_.uniform(0.1, 0.4))
                               : y_right_ + 0.5f * w + static_cast<float>(rng_.uniform(0.1, 0.4));
      const float x = alongPosition(-E_, E_);
      if (scene_.layout == RoadLayout::Crossing && std::abs(x - xc_) < 0.5f * wc_ + 5.0f)
        return false;
      const float yaw = (side > 0 ? kPiF : 0.0f) + (rng_.bernoulli(0.15) ? kPiF : 0.0f) +
                        jitter(2.0f) + turn(0.15f, 4.0f, 15.0f) +  // some pull in or out
                        bend_ * x;
      return tryPlace(o, x, y, gz_, yaw, 0.4f);
    }
    const Lane& l = lanes_list_[rng_.uniformInt(0, static_cast<int>(lanes_list_.size()) - 1)];
    const float off = static_cast<float>(rng_.uniform(-0.3, 0.3));
    const float t =
        l.along_x ? alongPosition(l.lo, l.hi) : static_cast<float>(rng_.uniform(l.lo, l.hi));
    const float yaw =
        (l.along_x ? (l.dir > 0 ? 0.0f : kPiF) : (l.dir > 0 ? 0.5f * kPiF : -0.5f * kPiF)) +
        jitter(2.5f) + turn(0.3f, 5.0f, 25.0f) +  // lane changes, turns
        (l.along_x ? bend_ * t : 0.0f);
    SceneObject& obj = o;
    obj.moving = true;
    return l.along_x ? tryPlace(o, t, l.c + off, gz_, yaw, 1.0f)
                     : tryPlace(o, l.c + off, t, gz_, yaw, 1.0f);
  }

  bool placeOnSidewalk(SceneObject& o, bool along_heading) {
    if (sidewalks_.empty()) return false;
    // Prefer sidewalks in front of the car.
    const Rect& s = sidewalks_[rng_.uniformInt(0, static_cast<int>(sidewalks_.size()) - 1)];
    const bool along_x = (s.x1 - s.x0) > (s.y1 - s.y0);
    float x, y;
    if (along_x) {
      x = alongPosition(std::max(s.x0, -E_), std::min(s.x1, E_));
      y = static_cast<float>(rng_.uniform(s.y0 + 0.4, s.y1 - 0.4));
    } else {
      x = static_cast<float>(rng_.uniform(s.x0 + 0.4, s.x1 - 0.4));
      y = static_cast<float>(rng_.uniform(std::max(s.y0, -E_), std::min(s.y1, E_)));
    }
    float yaw = static_cast<float>(rng_.uniform(0, 2 * kPiF));
    if (along_heading && rng_.bernoulli(0.7))
      yaw = (along_x ? 0.0f : 0.5f * kPiF) + (rng_.bernoulli(0.5) ? kPiF : 0.0f) + jitter(10.0f);
    return tryPlace(o, x, y, s.z, yaw, 0.15f);
  }

  bool placePedestrian(SceneObject& o) {
    if (rng_.bernoulli(0.75)) return placeOnSidewalk(o, true);
    // Crossing the street (at the zebra crossing if there is one) or walking at the road edge.
    float x = alongPosition(-E_, E_);
    if (scene_.layout == RoadLayout::Crossing && rng_.bernoulli(0.6))
      x = xc_ - 0.5f * wc_ - 2.5f + static_cast<float>(rng_.uniform(-1.0, 1.0));
    const float y = static_cast<float>(rng_.uniform(y_right_ + 0.4f, y_left_ - 0.4f));
    const float yaw = (rng_.bernoulli(0.5) ? 0.5f : -0.5f) * kPiF + jitter(15.0f);
    return tryPlace(o, x, y, gz_, yaw, 0.15f);
  }

  bool placeCyclist(SceneObject& o) {
    if (rng_.bernoulli(0.25)) return placeOnSidewalk(o, true);
    const Lane& l = lanes_list_[rng_.uniformInt(0, static_cast<int>(lanes_list_.size()) - 1)];
    // Near the right edge of the lane (right-hand traffic).
    const float off = l.dir * (-0.5f * l.width + static_cast<float>(rng_.uniform(0.5, 1.2)));
    const float t =
        l.along_x ? alongPosition(l.lo, l.hi) : static_cast<float>(rng_.uniform(l.lo, l.hi));
    const float yaw =
        (l.along_x ? (l.dir > 0 ? 0.0f : kPiF) : (l.dir > 0 ? 0.5f * kPiF : -0.5f * kPiF)) +
        jitter(4.0f);
    o.moving = true;
    return l.along_x ? tryPlace(o, t, l.c + off, gz_, yaw, 0.5f)
                     : tryPlace(o, l.c + (l.dir > 0 ? -off : off), t, gz_, yaw, 0.5f);
  }

  // Parking lanes lined with parked cars (and some vans), heading with the traffic.
  void fillParkingLanes() {
    for (int side = -1; side <= 1; side += 2) {
      const float lane = side > 0 ? park_l_ : park_r_;
      if (lane <= 0.0f) continue;
      const float yc = side > 0 ? y_left_ - 0.5f * lane : y_right_ + 0.5f * lane;
      float x = -E_ + static_cast<float>(rng_.uniform(0.0, 5.0));
      while (x < E_) {
        const ObjectClass c = rng_.bernoulli(0.12) ? ObjectClass::Van : ObjectClass::Car;
        SceneObject o = ObjectFactory::makeRandom(c, rng_);
        const float len = o.labelBox().length;
        if (rng_.bernoulli(p_.parking_lane_occupancy) &&
            !(scene_.layout == RoadLayout::Crossing &&
              std::abs(x + 0.5f * len - xc_) < 0.5f * wc_ + 6.0f)) {
          const float yaw = (side > 0 ? kPiF : 0.0f) + jitter(2.0f) + turn(0.1f, 3.0f, 10.0f) +
                            bend_ * (x + 0.5f * len);
          tryPlace(o, x + 0.5f * len, yc + side * static_cast<float>(rng_.uniform(-0.1, 0.25)), gz_,
                   yaw, 0.3f);
        }
        x += len + static_cast<float>(rng_.uniform(0.6, 3.5));
      }
    }
  }

  void placeRoadUsers() {
    // A bend: the road's heading drifts by bend_ rad per metre along it (a curve of radius
    // 100-330 m), so vehicles far ahead or behind are turned with it.  Only the vehicles turn
    // (the road, kerbs and buildings stay straight): what the car detector sees of a distant car
    // on a curve is the car turned.
    bend_ = rng_.bernoulli(0.35)
                ? static_cast<float>(rng_.uniform(0.003, 0.01)) * (rng_.bernoulli(0.5) ? 1 : -1)
                : 0.0f;
    fillParkingLanes();
    const int n = rng_.uniformInt(p_.min_objects, p_.max_objects);
    for (int i = 0; i < n; ++i) {
      const ObjectClass c = sampleClass();
      for (int attempt = 0; attempt < 25; ++attempt) {
        SceneObject o = ObjectFactory::makeRandom(c, rng_);
        bool ok = false;
        switch (c) {
          case ObjectClass::Car:
          case ObjectClass::Van:
          case ObjectClass::Truck:
          case ObjectClass::Misc:
            ok = placeVehicle(o);
            break;
          case ObjectClass::Pedestrian:
            ok = placePedestrian(o);
            break;
          case ObjectClass::PersonSitting:
            ok = placeOnSidewalk(o, false);
            break;
          case ObjectClass::Cyclist:
            ok = placeCyclist(o);
            break;
          case ObjectClass::Background:
            break;
        }
        if (ok) break;
      }
    }
  }

  const SceneParameters& p_;
  SimRandom rng_;
  float gz_;
  Scene scene_;
  std::vector<OrientedBox> boxes_;
  std::vector<Rect> sidewalks_;
  std::vector<Lane> lanes_list_;
  std::vector<Slot> slots_;
  int lanes_ = 1, lanes_c_ = 1;
  float bend_ = 0;  // heading drift along the road (rad / m), placeRoadUsers()
  float lane_w_ = 3.3f, park_r_ = 0, park_l_ = 0, y_right_ = 0, y_left_ = 0, curb_ = 0.12f;
  float sw_r_ = 3, sw_l_ = 3, E_ = 80, xc_ = 1e9f, wc_ = 0, swc_ = 0;
  float flat_ = 18.0f;  // flat ground behind the sidewalks before the terrain starts (m)
  float slope_[2] = {0, 0}, hill_amp_[2] = {0, 0}, hill_fx_[2] = {0, 0}, hill_fy_[2] = {0, 0},
        hill_ph_[2] = {0, 0};
};

}  // namespace

SceneGenerator::SceneGenerator(const SceneParameters& params, float mount_height)
    : params_(params), mount_height_(mount_height) {}

Scene SceneGenerator::generate(std::uint64_t seed, int frame) const {
  Builder b(params_, mount_height_, seed, frame);
  return b.build();
}

bool SceneGenerator::footprintFree(const Scene& scene, const OrientedBox& box, float margin) {
  for (const auto& o : scene.objects) {
    const OrientedBox b = o.labelBox();
    if (isSolid(b) && footprintsOverlap(b, box, margin)) return false;
  }
  return true;
}

}  // namespace pcl_vote3deep
