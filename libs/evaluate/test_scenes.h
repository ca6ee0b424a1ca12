// In-memory scenes for the tests of evaluate, each with a closed-form
// answer. Planes lie at z = 0, span [x0, x1] × [y0, y1] and face +z; their
// lightmap UVs map x and y linearly onto [0, 1]² unless a test lays them out.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "scene/scene.h"

namespace lm::evaluate::test {

using Eigen::Vector2d;
using Eigen::Vector3d;
using lm::scene::Scene;

/// Adds a mesh (world = local) and returns its index.
int add_mesh(Scene& scene, const std::vector<Vector3d>& V, const std::vector<Eigen::Vector3i>& F,
             const std::vector<Vector2d>& UV1, int material = -1);
/// Adds a material and returns its index.
int add_material(Scene& scene, const Vector3d& emission);

/// A receiver rectangle of grid × grid quads at z = 0, UVs ((x−x0)/(x1−x0), (y−y0)/(y1−y0)).
int add_plane(Scene& scene, double x0, double x1, double y0, double y1, int grid = 1);
/// A quad at height z facing −z (`down`) or +z, with its own material (emitter when `emission` > 0).
int add_quad(Scene& scene, double x0, double x1, double y0, double y1, double z, bool down,
             const Vector3d& emission = Vector3d::Zero());
/// A point light of `candela` at `position`.
void add_point_light(Scene& scene, const Vector3d& position, double candela);
/// A directional light of `lux` travelling along `direction`.
void add_directional_light(Scene& scene, const Vector3d& direction, double lux);

/// E at (x, y, 0) facing +z from a point light of I cd at (lx, ly, h): I·h / d³.
double point_irradiance(double I, double lx, double ly, double h, double x, double y);

/// E at (x, y, 0) facing +z from a Lambertian rectangle [x1, x2] × [y1, y2] at
/// height h facing down, radiance L nits: π·L times the corner view factors
/// (Howell's catalogue, C-11), summed with signs.
double rectangle_irradiance(double L, double x1, double x2, double y1, double y2, double h, double x, double y);

}  // namespace lm::evaluate::test
