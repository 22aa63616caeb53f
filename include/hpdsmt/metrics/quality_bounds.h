// SPDX-License-Identifier: GPL-3.0-or-later
// The paper's theoretical shape bounds (§5.1, Proposition 4; §7) as functions of the
// radius ratio c = alpha / beta of a well-placed, graded LR-PDS, c in (0, 1].
//
// All three bounds come from one fact: every angle of a triangle of the LRDC is at least
// theta_min = asin(c / 2). The worst aspect ratio under that constraint is the isosceles
// triangle whose two base angles equal theta_min, with Q = sqrt(3) cot(theta_min), which is
// exactly (2 sqrt(3) / c) sqrt(1 - (c/2)^2). For c = 0.95 this gives 3.2088, theta_min =
// 28.36 deg and theta_max = 180 - 2 theta_min = 123.28 deg.
//
// The paper's §7 quotes "~2.79" for the aspect-ratio bound at c = 0.95, together with the
// (correct) 28.36 and 123.28 degrees. 2.79 is what the formula gives at 1 / c = beta / alpha,
// i.e. with the ratio plugged in upside down; it is inconsistent with the quoted angles.
// paper_quoted_aspect_ratio reproduces that number for reports; nothing should check
// against it. See docs/metrics.md.
#pragma once

namespace hpdsmt {

/// Upper bound on the aspect ratio Q = sqrt(3) L^2 / (4 A): (2 sqrt(3) / c) sqrt(1 - (c/2)^2).
/// 3.2088 at c = 0.95; 3 at c = 1 (the 30-30-120 triangle); grows as c decreases.
/// Throws InvalidArgument unless 0 < c <= 1.
[[nodiscard]] double aspect_ratio_bound(double c);

/// Lower bound on every angle, in degrees: asin(c / 2). 28.36 at c = 0.95, 30 at c = 1.
/// Throws InvalidArgument unless 0 < c <= 1.
[[nodiscard]] double min_angle_bound_degrees(double c);

/// Upper bound on every angle, in degrees: 180 - 2 min_angle_bound_degrees(c). 123.28 at
/// c = 0.95. Throws InvalidArgument unless 0 < c <= 1.
[[nodiscard]] double max_angle_bound_degrees(double c);

/// Documented curiosity, not a bound: the value the paper quotes in §7 (~2.79 for c = 0.95),
/// which is the aspect-ratio formula evaluated at 1 / c. NaN for c < 0.5, where 1 / c > 2
/// and the formula is undefined. Throws InvalidArgument unless 0 < c <= 1.
[[nodiscard]] double paper_quoted_aspect_ratio(double c);

}  // namespace hpdsmt
