// md/box.hpp -- the Lees-Edwards box: a periodic L_x x L_y cell sheared along x.
//
// The image of the cell above (y + L_y) is displaced by the running offset delta along x and
// moves with the velocity jump gdot L_y(t):
//   image above of (x, y, v_x) = (x + delta, y + L_y, v_x + gdot L_y),   d(delta)/dt = gdot L_y(t).
// The imposed flow is u_x(y) = gdot (y - L_y/2), consistent with the images. delta is kept in
// [-L_x/2, L_x/2) (the tilt of the equivalent triclinic cell, as LAMMPS and extended XYZ write it).
// The minimum image of r_j - r_i picks the y image first (|dy| <= L_y/2), then the x image.
// It is exactly antisymmetric (image(r_i - r_j) = -image(r_j - r_i)), so pair forces cancel.
#pragma once

#include <cmath>

namespace md {

struct LeesEdwardsBox {
  double lx = 1.0;      //!< cell width (x, flow direction)
  double ly = 1.0;      //!< cell height (y, gradient direction); breathes under the barostat
  double offset = 0.0;  //!< delta: x shift of the image above, in [-lx/2, lx/2)
  double rate = 0.0;    //!< gdot, the imposed strain rate

  double area() const { return lx * ly; }
  //! Velocity jump across the boundary, gdot L_y(t).
  double velocity_jump() const { return rate * ly; }
  //! Imposed flow u_x(y) = gdot (y - L_y/2).
  double flow(double y) const { return flow_at(rate, y, 0.5 * ly); }
  //! The same with gdot and L_y/2 given (hoisted by the engine's loops).
  static double flow_at(double rate, double y, double half_ly) { return rate * (y - half_ly); }

  //! Minimum image of the displacement (dx, dy) = r_j - r_i, in place. Returns the image index
  //! s in {-1, 0, 1}: the image used is r_j + s (delta, L_y); its x velocity is v_j + s gdot L_y.
  int minimum_image(double& dx, double& dy) const {
    return static_cast<int>(minimum_image_of(dx, dy, lx, ly, 0.5 * lx, 0.5 * ly, offset));
  }
  //! The same for a cell given by its sides, half sides and offset (the form the pair kernel
  //! calls with them hoisted): the y image first (|dy| <= L_y/2), then two folds of x into
  //! [-L_x/2, L_x/2]. Written with 0/1 factors instead of branches, so that a loop that inlines
  //! it vectorises; x - 0 L == x exactly, so it equals the branching form. Returns s as a double.
  static double minimum_image_of(double& dx, double& dy, double lx, double ly, double hlx, double hly,
                                 double offset) {
    const double up = dy > hly ? 1.0 : 0.0, dn = dy < -hly ? 1.0 : 0.0;
    dy = dy - up * ly + dn * ly;
    dx = dx - up * offset + dn * offset;
    for (int k = 0; k < 2; ++k) {  // dx is within (-2 lx, 2 lx) here
      const double hi = dx > hlx ? 1.0 : 0.0, lo = dx < -hlx ? 1.0 : 0.0;
      dx = dx - hi * lx + lo * lx;
    }
    return dn - up;
  }

  //! The displacement r_j - r_i and relative velocity v_j - v_i of the nearest image of j,
  //! with the image's x velocity shifted by s gdot L_y.
  void pair(double xi, double yi, double vxi, double vyi, double xj, double yj, double vxj,
            double vyj, double& dx, double& dy, double& dvx, double& dvy) const {
    dx = xj - xi;
    dy = yj - yi;
    const int s = minimum_image(dx, dy);
    dvx = vxj + s * velocity_jump() - vxi;
    dvy = vyj - vyi;
  }

  //! Advances the offset by gdot L_y dt, kept in [-lx/2, lx/2).
  void advance_offset(double dt) {
    offset += rate * ly * dt;
    offset -= lx * std::floor(offset / lx + 0.5);
  }

  //! Maps a point back into [0, lx) x [0, ly) and applies the velocity jump when it crosses the
  //! y boundary. Returns the lattice shift applied, (sx, sy) to add to any companion point.
  //! Written with selects, not branches, so that a loop over particles that inlines it
  //! vectorises (the engine's drift); each select does what the branch it stands for did.
  void wrap(double& x, double& y, double& vx, double& shift_x, double& shift_y) const {
    const double lx_below = std::nextafter(lx, 0.0), ly_below = std::nextafter(ly, 0.0);
    const double jump = velocity_jump();
    const bool up = y >= ly, down = y < 0.0;  // down: only when not up
    shift_x = up ? 0.0 - offset : (down ? 0.0 + offset : 0.0);
    shift_y = up ? 0.0 - ly : (down ? 0.0 + ly : 0.0);
    y = up ? y - ly : (down ? y + ly : y);
    x = up ? x - offset : (down ? x + offset : x);
    vx = up ? vx - jump : (down ? vx + jump : vx);
    for (int k = 0; k < 2; ++k) {
      const bool right = x >= lx, left = x < 0.0;
      shift_x = right ? shift_x - lx : (left ? shift_x + lx : shift_x);
      x = right ? x - lx : (left ? x + lx : x);
    }
    y = y >= ly ? ly_below : y;  // y + ly rounded up onto ly
    x = x >= lx ? lx_below : x;
  }
};

}  // namespace md
