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

// s in [0, 1]: linear blend of the vectors, and rotation along the relative
// rotation from a to b (constant angular rate about a fixed axis).
inline Kinematics interpolate(const Kinematics &a, const Kinematics &b, double s) {
    Kinematics out;
    out.position = a.position + s * (b.position - a.position);
    Eigen::AngleAxisd relative(a.orientation.transpose() * b.orientation);
    out.orientation = a.orientation * Eigen::AngleAxisd(s * relative.angle(), relative.axis()).toRotationMatrix();
    out.velocity = a.velocity + s * (b.velocity - a.velocity);
    out.angular_velocity = a.angular_velocity + s * (b.angular_velocity - a.angular_velocity);
    out.acceleration = a.acceleration + s * (b.acceleration - a.acceleration);
    out.angular_acceleration = a.angular_acceleration + s * (b.angular_acceleration - a.angular_acceleration);
    return out;
}

// Largest deviation of R from a rotation matrix (|R^T R - I| and det - 1).
inline double rotation_defect(const Mat3 &r) {
    return std::max((r.transpose() * r - Mat3::Identity()).cwiseAbs().maxCoeff(), std::abs(r.determinant() - 1.0));
}

}  // namespace lf
