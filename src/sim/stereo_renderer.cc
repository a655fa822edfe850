#include "sim/stereo_renderer.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace sigma {
namespace sim {
namespace {

uint64_t splitmix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

struct V3 {
  double x, y, z;
};

// Sutherland-Hodgman clip of a convex polygon against z >= near.
int clipNear(const V3* in, int n, V3* out, double near) {
  int m = 0;
  for (int k = 0; k < n; ++k) {
    const V3& a = in[k];
    const V3& b = in[(k + 1) % n];
    const bool ain = a.z >= near, bin = b.z >= near;
    if (ain) out[m++] = a;
    if (ain != bin) {
      const double t = (near - a.z) / (b.z - a.z);
      out[m++] = {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), near};
    }
  }
  return m;
}

inline float sampleBilinear(const Texture::Level& L, double s, double t, bool wrap) {
  s -= 0.5;
  t -= 0.5;
  const double fs = std::floor(s), ft = std::floor(t);
  const float ws = static_cast<float>(s - fs), wt = static_cast<float>(t - ft);
  long x0 = static_cast<long>(fs), y0 = static_cast<long>(ft);
  long x1 = x0 + 1, y1 = y0 + 1;
  const long W = L.width, H = L.height;
  if (wrap) {
    if ((W & (W - 1)) == 0 && (H & (H - 1)) == 0) {  // powers of two: mask (also for < 0)
      x0 &= W - 1;
      y0 &= H - 1;
    } else {
      x0 %= W; if (x0 < 0) x0 += W;
      y0 %= H; if (y0 < 0) y0 += H;
    }
    x1 = x0 + 1 == W ? 0 : x0 + 1;
    y1 = y0 + 1 == H ? 0 : y0 + 1;
  } else {
    x0 = std::min(std::max(x0, 0L), W - 1);
    x1 = std::min(std::max(x1, 0L), W - 1);
    y0 = std::min(std::max(y0, 0L), H - 1);
    y1 = std::min(std::max(y1, 0L), H - 1);
  }
  const unsigned char* r0 = L.pixels.data() + y0 * W;
  const unsigned char* r1 = L.pixels.data() + y1 * W;
  const float top = r0[x0] + ws * (r0[x1] - r0[x0]);
  const float bot = r1[x0] + ws * (r1[x1] - r1[x0]);
  return top + wt * (bot - top);
}

// (B, G, R) / V of the HSV colour (hue [deg], saturation): multiply by the grey level.
cv::Vec3f hsvFactors(double hue, double sat) {
  double h = std::fmod(hue, 360.0);
  if (h < 0) h += 360;
  const double hp = h / 60.0;
  const double x = 1.0 - std::abs(std::fmod(hp, 2.0) - 1.0);
  double r = 0, g = 0, b = 0;  // chroma-normalised hexcone
  if (hp < 1) { r = 1; g = x; }
  else if (hp < 2) { r = x; g = 1; }
  else if (hp < 3) { g = 1; b = x; }
  else if (hp < 4) { g = x; b = 1; }
  else if (hp < 5) { r = x; b = 1; }
  else { r = 1; b = x; }
  auto f = [&](double c) { return static_cast<float>(1.0 - sat + sat * c); };
  return cv::Vec3f(f(b), f(g), f(r));
}

}  // namespace

struct StereoRenderer::Impl {
  const World& world;
  StereoCamera cam;
  RenderOptions opt;
  std::vector<Quad> dynamic_quads;
  std::vector<std::pair<double, const Quad*>> order;
  std::vector<const Quad*> owner;  // colour view: the quad seen at each pixel

  Impl(const World& w, const StereoCamera& c, const RenderOptions& o)
      : world(w), cam(c), opt(o) {}

  void rasterize(const Quad& q, const Eigen::Isometry3d& T_cam_world, float* img,
                 float* zbuf, float* skinbuf, const Quad** ownbuf) const;
  void view(const Eigen::Isometry3d& T_world_cam, double t, cv::Mat* intensity,
            cv::Mat* depth, cv::Mat* skin = nullptr);
  // gain, blur, noise, 8 bits; `f` is CV_32FC1 or CV_32FC3.
  void finish(const cv::Mat& intensity, uint64_t noise_seed, cv::Mat* out) const;
};

void StereoRenderer::Impl::rasterize(const Quad& q, const Eigen::Isometry3d& T_cam_world,
                                     float* img, float* zbuf, float* skinbuf,
                                     const Quad** ownbuf) const {
  const Eigen::Vector3d o = T_cam_world * q.origin;
  const Eigen::Vector3d u = T_cam_world.linear() * q.u;
  const Eigen::Vector3d v = T_cam_world.linear() * q.v;
  const Eigen::Vector3d n = u.cross(v);
  const double no = n.dot(o);  // < 0: the camera (origin) sees the front side
  if (!q.two_sided && no >= 0) return;
  if (std::abs(no) < 1e-12) return;

  const double near = opt.near_clip;
  V3 poly[4] = {{o.x(), o.y(), o.z()},
                {o.x() + u.x(), o.y() + u.y(), o.z() + u.z()},
                {o.x() + u.x() + v.x(), o.y() + u.y() + v.y(), o.z() + u.z() + v.z()},
                {o.x() + v.x(), o.y() + v.y(), o.z() + v.z()}};
  V3 clipped[8];
  const int m = clipNear(poly, 4, clipped, near);
  if (m < 3) return;
  double px[8], py[8];
  double ymin = 1e300, ymax = -1e300, xmin = 1e300, xmax = -1e300;
  for (int k = 0; k < m; ++k) {
    px[k] = cam.fx * clipped[k].x / clipped[k].z + cam.cx;
    py[k] = cam.fy * clipped[k].y / clipped[k].z + cam.cy;
    ymin = std::min(ymin, py[k]);
    ymax = std::max(ymax, py[k]);
    xmin = std::min(xmin, px[k]);
    xmax = std::max(xmax, px[k]);
  }
  const int W = cam.width, H = cam.height;
  if (xmax < -1 || xmin > W || ymax < -1 || ymin > H) return;
  const int j0 = std::max(0, static_cast<int>(std::ceil(ymin - 1e-3)));
  const int j1 = std::min(H - 1, static_cast<int>(std::floor(ymax + 1e-3)));
  if (j0 > j1) return;

  const double n2 = n.squaredNorm();
  const Eigen::Vector3d du = v.cross(n) / n2, dv = n.cross(u) / n2;
  const double ao = du.dot(o), bo = dv.dot(o);
  const Texture* tex = q.texture >= 0 ? &world.textures[q.texture] : nullptr;
  const bool wrap = q.repeat_u != 1.0 || q.repeat_v != 1.0;
  double tpm2 = 0;  // (texels per metre)^2 at level 0
  int max_level = 0;
  if (tex) {
    const double tu = q.repeat_u * tex->width() / u.norm();
    const double tv = q.repeat_v * tex->height() / v.norm();
    tpm2 = std::max(tu * tu, tv * tv);
    max_level = static_cast<int>(tex->levels.size()) - 1;
  }
  const double nn = std::sqrt(n2);
  const double ifx = 1.0 / cam.fx, ify = 1.0 / cam.fy;
  const double fx2 = cam.fx * cam.fx;
  const float shade = static_cast<float>(q.shade);
  const float flat = static_cast<float>(128.0 * q.shade);
  const bool has_skin = skinbuf && tex && !tex->skin.empty();

  for (int j = j0; j <= j1; ++j) {
    double xl = 1e300, xr = -1e300;
    for (int k = 0; k < m; ++k) {
      const int k2 = (k + 1) % m;
      const double ya = py[k], yb = py[k2];
      if ((ya <= j && yb >= j) || (yb <= j && ya >= j)) {
        if (ya == yb) {
          xl = std::min(xl, std::min(px[k], px[k2]));
          xr = std::max(xr, std::max(px[k], px[k2]));
        } else {
          const double x = px[k] + (j - ya) * (px[k2] - px[k]) / (yb - ya);
          xl = std::min(xl, x);
          xr = std::max(xr, x);
        }
      }
    }
    if (xl > xr) continue;
    const int i0 = std::max(0, static_cast<int>(std::ceil(xl - 1e-3)));
    const int i1 = std::min(W - 1, static_cast<int>(std::floor(xr + 1e-3)));
    if (i0 > i1) continue;
    const double yj = (j - cam.cy) * ify;
    // d(i) = (xi, yj, 1) with xi = (i - cx) / fx: every dot product with d is linear in i.
    const double nd_c = n.y() * yj + n.z() - n.x() * cam.cx * ifx, nd_i = n.x() * ifx;
    const double ad_c = du.y() * yj + du.z() - du.x() * cam.cx * ifx, ad_i = du.x() * ifx;
    const double bd_c = dv.y() * yj + dv.z() - dv.x() * cam.cx * ifx, bd_i = dv.x() * ifx;
    float* irow = img + static_cast<size_t>(j) * W;
    float* zrow = zbuf + static_cast<size_t>(j) * W;
    float* srow = skinbuf ? skinbuf + static_cast<size_t>(j) * W : nullptr;
    const Quad** orow = ownbuf ? ownbuf + static_cast<size_t>(j) * W : nullptr;
    for (int i = i0; i <= i1; ++i) {
      const double denom = nd_c + nd_i * i;
      if (denom == 0) continue;
      const double z = no / denom;
      if (!(z >= near) || z >= zrow[i]) continue;
      zrow[i] = static_cast<float>(z);
      if (srow) srow[i] = 0.f;
      if (orow) orow[i] = &q;
      if (!tex) {
        irow[i] = flat;
        continue;
      }
      double a = z * (ad_c + ad_i * i) - ao;
      double b = z * (bd_c + bd_i * i) - bo;
      a = std::min(1.0, std::max(0.0, a));
      b = std::min(1.0, std::max(0.0, b));
      // Footprint of the pixel in level-0 texels (geometric mean of the two axes).
      const double xi = (i - cam.cx) * ifx;
      const double dn = std::sqrt(xi * xi + yj * yj + 1.0);
      const double f2 = z * z * tpm2 / fx2 * nn * dn / std::abs(denom);
      int level = f2 < 0.5 ? 0 : (std::ilogb(2.0 * f2) >> 1);
      if (level > max_level) level = max_level;
      const Texture::Level& L = tex->levels[level];
      irow[i] = shade * sampleBilinear(L, a * q.repeat_u * L.width,
                                       (1.0 - b) * q.repeat_v * L.height, wrap);
      if (has_skin) {
        const Texture::Level& S = tex->skin[level];
        srow[i] = sampleBilinear(S, a * q.repeat_u * S.width, (1.0 - b) * q.repeat_v * S.height,
                                 wrap) * (1.f / 255.f);
      }
    }
  }
}

void StereoRenderer::Impl::view(const Eigen::Isometry3d& T_world_cam, double t,
                                cv::Mat* intensity, cv::Mat* depth, cv::Mat* skin) {
  intensity->create(cam.height, cam.width, CV_32FC1);
  float* skinbuf = nullptr;
  const Quad** ownbuf = nullptr;
  if (skin) {
    skin->create(cam.height, cam.width, CV_32FC1);
    skin->setTo(cv::Scalar(0));
    skinbuf = skin->ptr<float>();
    owner.assign(static_cast<size_t>(cam.width) * cam.height, nullptr);
    ownbuf = owner.data();
  }
  depth->create(cam.height, cam.width, CV_32FC1);
  intensity->setTo(cv::Scalar(opt.background));
  depth->setTo(cv::Scalar(std::numeric_limits<float>::infinity()));
  const Eigen::Isometry3d T_cam_world = T_world_cam.inverse();
  float* img = intensity->ptr<float>();
  float* zbuf = depth->ptr<float>();
  // Front to back (by the distance of the nearest point of each quad to the camera) so that
  // the depth test rejects hidden pixels before their texture lookup.
  dynamic_quads.clear();
  world.peopleQuads(t, &dynamic_quads);
  const Eigen::Vector3d eye = T_world_cam.translation();
  order.clear();
  auto add = [&](const Quad& q) {
    const Eigen::Vector3d d = eye - q.origin;
    const double uu = q.u.squaredNorm(), vv = q.v.squaredNorm();
    const double a = std::min(1.0, std::max(0.0, d.dot(q.u) / uu));
    const double b = std::min(1.0, std::max(0.0, d.dot(q.v) / vv));
    order.emplace_back((q.origin + a * q.u + b * q.v - eye).squaredNorm(), &q);
  };
  for (const Quad& q : world.quads) add(q);
  for (const Quad& q : dynamic_quads) add(q);
  std::sort(order.begin(), order.end(),
            [](const std::pair<double, const Quad*>& x, const std::pair<double, const Quad*>& y) {
              return x.first < y.first;
            });
  for (const auto& e : order) rasterize(*e.second, T_cam_world, img, zbuf, skinbuf, ownbuf);
  const size_t n = static_cast<size_t>(cam.width) * cam.height;
  for (size_t k = 0; k < n; ++k)
    if (std::isinf(zbuf[k])) zbuf[k] = 0.f;
}

void StereoRenderer::Impl::finish(const cv::Mat& intensity, uint64_t noise_seed,
                                  cv::Mat* out) const {
  cv::Mat f = intensity;
  if (opt.gain != 1.0) f = f * opt.gain;
  if (opt.blur_px >= 1.5) {  // (works on 1 or 3 channels)
    const int k = static_cast<int>(std::lround(opt.blur_px));
    cv::Mat b;
    cv::blur(f, b, cv::Size(k, 1), cv::Point(-1, -1), cv::BORDER_REPLICATE);
    f = b;
  }
  if (opt.pixel_noise_sigma > 0) {
    cv::Mat noise(f.size(), f.type());
    cv::RNG rng(noise_seed);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, opt.pixel_noise_sigma);
    f = f + noise;
  }
  f.convertTo(*out, f.channels() == 3 ? CV_8UC3 : CV_8UC1);  // rounds and saturates
}

StereoRenderer::StereoRenderer(const World& world, const StereoCamera& cam,
                               const RenderOptions& opt)
    : impl_(new Impl(world, cam, opt)) {
  if (cam.width <= 0 || cam.height <= 0 || cam.fx <= 0 || cam.fy <= 0)
    throw std::runtime_error("StereoRenderer: invalid camera (size or focal length <= 0)");
}

StereoRenderer::~StereoRenderer() = default;

void StereoRenderer::setOptions(const RenderOptions& opt) { impl_->opt = opt; }
const RenderOptions& StereoRenderer::options() const { return impl_->opt; }
const StereoCamera& StereoRenderer::camera() const { return impl_->cam; }

void StereoRenderer::renderView(const Eigen::Isometry3d& T_world_cam, double t,
                                cv::Mat* intensity, cv::Mat* depth) {
  cv::Mat i, d;
  impl_->view(T_world_cam, t, &i, &d);
  if (intensity) *intensity = i;
  if (depth) *depth = d;
}

void StereoRenderer::render(const Eigen::Isometry3d& T_world_cam, double t, cv::Mat* left,
                            cv::Mat* right, cv::Mat* left_depth, cv::Mat* left_color) {
  uint64_t tbits;
  std::memcpy(&tbits, &t, sizeof(t));
  const uint64_t base = splitmix(splitmix(impl_->opt.seed) ^ tbits);
  if (left || left_depth || left_color) {
    cv::Mat i, d, skin;
    impl_->view(T_world_cam, t, &i, &d, left_color ? &skin : nullptr);
    if (left) impl_->finish(i, splitmix(base ^ 1), left);
    if (left_depth) *left_depth = d;
    if (left_color) {
      // Each surface in its HSV colour (hue, saturation; value = the grey level), its skin
      // texels in its skin colour (default 11 deg, 0.5), blended by the skin mask.
      cv::Mat bgr(i.size(), CV_32FC3);
      for (int y = 0; y < i.rows; ++y) {
        const float* ip = i.ptr<float>(y);
        const float* sp = skin.ptr<float>(y);
        const Quad* const* qp = impl_->owner.data() + static_cast<size_t>(y) * i.cols;
        cv::Vec3f* op = bgr.ptr<cv::Vec3f>(y);
        for (int x = 0; x < i.cols; ++x) {
          const Quad* q = qp[x];
          const float m = sp[x];
          cv::Vec3f c = q && q->saturation > 0 ? hsvFactors(q->hue, q->saturation)
                                               : cv::Vec3f(1, 1, 1);
          if (q && m > 0)
            c = (1.f - m) * c + m * hsvFactors(q->skin_hue, q->skin_saturation);
          op[x] = ip[x] * c;
        }
      }
      impl_->finish(bgr, splitmix(base ^ 3), left_color);
    }
  }
  if (right) {
    Eigen::Isometry3d T_world_right = T_world_cam * Eigen::Translation3d(impl_->cam.baseline, 0, 0);
    cv::Mat i, d;
    impl_->view(T_world_right, t, &i, &d);
    impl_->finish(i, splitmix(base ^ 2), right);
  }
}

}  // namespace sim
}  // namespace sigma
