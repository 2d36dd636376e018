#pragma once
// Uniform staggered (MAC) grid over the box [0,Lx]x[0,Ly]x[0,Lz]. Pressure and eps_f live at cell
// centres; each velocity component lives on the faces normal to it. All fields are flat arrays
// with x fastest, so that a z-column is a strided line and an x-row is contiguous.
//
//   cell (i,j,k)   : i + nx*(j + ny*k),            0<=i<nx,  0<=j<ny,  0<=k<nz
//   x-face (i,j,k) : i + (nx+1)*(j + ny*k),         0<=i<=nx  (face i is at x = i dx)
//   y-face (i,j,k) : i + nx*(j + (ny+1)*k),         0<=j<=ny
//   z-face (i,j,k) : i + nx*(j + ny*k),             0<=k<=nz  (z-face k is the bottom of cell k)
#include <cstddef>
#include <stdexcept>

#include "fluidbed/core/vec.hpp"

namespace fluidbed {

struct MacGrid {
  int nx = 1, ny = 1, nz = 1;
  double lx_m = 1, ly_m = 1, lz_m = 1;
  double dx_m = 1, dy_m = 1, dz_m = 1;

  MacGrid() = default;
  MacGrid(int nx_, int ny_, int nz_, const Vec3& box_m)
      : nx(nx_), ny(ny_), nz(nz_), lx_m(box_m.x()), ly_m(box_m.y()), lz_m(box_m.z()) {
    if (nx < 1 || ny < 1 || nz < 1) throw std::invalid_argument("MacGrid: every cell count must be >= 1");
    if (!(lx_m > 0 && ly_m > 0 && lz_m > 0)) throw std::invalid_argument("MacGrid: box sides must be > 0");
    dx_m = lx_m / nx;
    dy_m = ly_m / ny;
    dz_m = lz_m / nz;
  }

  std::size_t cell_count() const { return static_cast<std::size_t>(nx) * ny * nz; }
  std::size_t xface_count() const { return static_cast<std::size_t>(nx + 1) * ny * nz; }
  std::size_t yface_count() const { return static_cast<std::size_t>(nx) * (ny + 1) * nz; }
  std::size_t zface_count() const { return static_cast<std::size_t>(nx) * ny * (nz + 1); }
  double cell_volume_m3() const { return dx_m * dy_m * dz_m; }

  std::size_t cell(int i, int j, int k) const {
    return static_cast<std::size_t>(i) + static_cast<std::size_t>(nx) * (static_cast<std::size_t>(j) + static_cast<std::size_t>(ny) * k);
  }
  std::size_t xface(int i, int j, int k) const {
    return static_cast<std::size_t>(i) + static_cast<std::size_t>(nx + 1) * (static_cast<std::size_t>(j) + static_cast<std::size_t>(ny) * k);
  }
  std::size_t yface(int i, int j, int k) const {
    return static_cast<std::size_t>(i) + static_cast<std::size_t>(nx) * (static_cast<std::size_t>(j) + static_cast<std::size_t>(ny + 1) * k);
  }
  std::size_t zface(int i, int j, int k) const { return cell(i, j, k); }

  Vec3 cell_centre(int i, int j, int k) const { return {(i + 0.5) * dx_m, (j + 0.5) * dy_m, (k + 0.5) * dz_m}; }
};

}  // namespace fluidbed
