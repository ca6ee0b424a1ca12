#include "evaluate/test_scenes.h"

#include <cmath>

namespace lm::evaluate::test {

int add_mesh(Scene& scene, const std::vector<Vector3d>& V, const std::vector<Eigen::Vector3i>& F,
             const std::vector<Vector2d>& UV1, int material) {
  lm::scene::Mesh mesh;
  mesh.name = "mesh" + std::to_string(scene.meshes.size());
  mesh.V.resize(Eigen::Index(V.size()), 3);
  for (std::size_t i = 0; i < V.size(); ++i) mesh.V.row(Eigen::Index(i)) = V[i].transpose();
  mesh.F.resize(Eigen::Index(F.size()), 3);
  for (std::size_t i = 0; i < F.size(); ++i) mesh.F.row(Eigen::Index(i)) = F[i].transpose();
  if (!UV1.empty()) {
    mesh.UV1.resize(Eigen::Index(UV1.size()), 2);
    for (std::size_t i = 0; i < UV1.size(); ++i) mesh.UV1.row(Eigen::Index(i)) = UV1[i].transpose();
  }
  mesh.material = material;
  scene.meshes.push_back(mesh);
  return int(scene.meshes.size()) - 1;
}

int add_material(Scene& scene, const Vector3d& emission) {
  lm::scene::Material m;
  m.name = "material" + std::to_string(scene.materials.size());
  m.emission = emission;
  scene.materials.push_back(m);
  return int(scene.materials.size()) - 1;
}

int add_plane(Scene& scene, double x0, double x1, double y0, double y1, int grid) {
  std::vector<Vector3d> V;
  std::vector<Vector2d> UV;
  std::vector<Eigen::Vector3i> F;
  for (int j = 0; j <= grid; ++j) {
    for (int i = 0; i <= grid; ++i) {
      const double s = double(i) / grid, t = double(j) / grid;
      V.emplace_back(x0 + s * (x1 - x0), y0 + t * (y1 - y0), 0.0);
      UV.emplace_back(s, t);
    }
  }
  for (int j = 0; j < grid; ++j) {
    for (int i = 0; i < grid; ++i) {
      const int a = j * (grid + 1) + i, b = a + 1, c = a + grid + 1, d = c + 1;
      F.emplace_back(a, b, d);
      F.emplace_back(a, d, c);
    }
  }
  return add_mesh(scene, V, F, UV, add_material(scene, Vector3d::Zero()));
}

int add_quad(Scene& scene, double x0, double x1, double y0, double y1, double z, bool down,
             const Vector3d& emission) {
  const std::vector<Vector3d> V{{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}};
  std::vector<Eigen::Vector3i> F{{0, 1, 2}, {0, 2, 3}};
  if (down) F = {{0, 2, 1}, {0, 3, 2}};
  const std::vector<Vector2d> UV(4, Vector2d(1, 1));
  return add_mesh(scene, V, F, UV, add_material(scene, emission));
}

void add_point_light(Scene& scene, const Vector3d& position, double candela) {
  lm::scene::PunctualLight light;
  light.type = lm::scene::LightType::Point;
  light.position = position;
  light.intensity = candela;
  scene.lights.push_back(light);
}

void add_directional_light(Scene& scene, const Vector3d& direction, double lux) {
  lm::scene::PunctualLight light;
  light.type = lm::scene::LightType::Directional;
  light.direction = direction.normalized();
  light.intensity = lux;
  scene.lights.push_back(light);
}

double point_irradiance(double I, double lx, double ly, double h, double x, double y) {
  const double d2 = (x - lx) * (x - lx) + (y - ly) * (y - ly) + h * h;
  return I * h / (d2 * std::sqrt(d2));
}

namespace {

// View factor from a differential area to a parallel a × b rectangle at
// distance c, the area's normal through one corner (Howell C-11).
double corner_factor(double a, double b, double c) {
  if (a == 0 || b == 0) return 0;
  const double sign = (a < 0) != (b < 0) ? -1.0 : 1.0;
  const double A = std::abs(a) / c, B = std::abs(b) / c;
  const double sa = std::sqrt(1 + A * A), sb = std::sqrt(1 + B * B);
  return sign / (2 * M_PI) * (A / sa * std::atan(B / sa) + B / sb * std::atan(A / sb));
}

}  // namespace

double rectangle_irradiance(double L, double x1, double x2, double y1, double y2, double h, double x, double y) {
  const double F = corner_factor(x2 - x, y2 - y, h) - corner_factor(x1 - x, y2 - y, h) -
                   corner_factor(x2 - x, y1 - y, h) + corner_factor(x1 - x, y1 - y, h);
  return M_PI * L * F;
}

}  // namespace lm::evaluate::test
