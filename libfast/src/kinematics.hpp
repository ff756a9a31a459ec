// Rigid-body kinematics of the tower-base point and their interpolation
// between two host steps.
#pragma once

#include <Eigen/Dense>

namespace lf {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

struct Kinematics {
    Vec3 position = Vec3::Zero();
    Mat3 orientation = Mat3::Identity();  // body-to-global
    Vec3 velocity = Vec3::Zero();
    Vec3 angular_velocity = Vec3::Zero();
    Vec3 acceleration = Vec3::Zero();
    Vec3 angular_acceleration = Vec3::Zero();
};

// Reads the LF_KIN_SIZE layout documented in libfast.h.
inline Kinematics unpack_kinematics(const double *k) {
    Kinematics out;
    out.position = Vec3(k[0], k[1], k[2]);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) out.orientation(i, j) = k[3 + 3 * i + j];
    out.velocity = Vec3(k[12], k[13], k[14]);
    out.angular_velocity = Vec3(k[15], k[16], k[17]);
    out.acceleration = Vec3(k[18], k[19], k[20]);
    out.angular_acceleration = Vec3(k[21], k[22], k[23]);
    return out;
}

// State at a + s (b - a), s in [0, 1], over an interval of `span` seconds:
// positions and velocities on cubic Hermite curves (through the end values and
// their derivatives, the velocities and accelerations), accelerations linear,
// and the orientation along the relative rotation from a to b.
inline Kinematics interpolate(const Kinematics &a, const Kinematics &b, double s, double span) {
    const double s2 = s * s, s3 = s2 * s;
    const double h00 = 2 * s3 - 3 * s2 + 1, h10 = (s3 - 2 * s2 + s) * span;
    const double h01 = -2 * s3 + 3 * s2, h11 = (s3 - s2) * span;
    Kinematics out;
    out.position = h00 * a.position + h10 * a.velocity + h01 * b.position + h11 * b.velocity;
    out.velocity = h00 * a.velocity + h10 * a.acceleration + h01 * b.velocity + h11 * b.acceleration;
    out.angular_velocity =
        h00 * a.angular_velocity + h10 * a.angular_acceleration + h01 * b.angular_velocity + h11 * b.angular_acceleration;
    Eigen::AngleAxisd relative(a.orientation.transpose() * b.orientation);
    out.orientation = a.orientation * Eigen::AngleAxisd(s * relative.angle(), relative.axis()).toRotationMatrix();
    out.acceleration = a.acceleration + s * (b.acceleration - a.acceleration);
    out.angular_acceleration = a.angular_acceleration + s * (b.angular_acceleration - a.angular_acceleration);
    return out;
}

// Largest deviation of R from a rotation matrix (|R^T R - I| and det - 1).
inline double rotation_defect(const Mat3 &r) {
    return std::max((r.transpose() * r - Mat3::Identity()).cwiseAbs().maxCoeff(), std::abs(r.determinant() - 1.0));
}

}  // namespace lf
