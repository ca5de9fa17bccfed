//! Spline motion paths with constant-speed travel: Catmull-Rom through
//! points (centripetal, so it neither loops nor cusps), or cubic Bézier
//! segments, reparameterised by arc length so that
//! equal steps of the parameter cover equal distances (a bird does not
//! speed up where control points are far apart).

use glam::Vec2;

/// Samples per curve segment in the arc-length table: enough that the
/// chord error on game-sized curves is well under a pixel.
const SAMPLES: usize = 64;

/// A curve made of cubic segments, walked at constant speed.
///
/// ```
/// use zoetrope::anim::Path;
/// use zoetrope::glam::Vec2;
///
/// // Through three points: a Catmull-Rom spline, open.
/// let flight = Path::catmull_rom(&[Vec2::ZERO, Vec2::new(50.0, 0.0), Vec2::new(100.0, 0.0)], false)
///     .unwrap();
/// assert!((flight.length() - 100.0).abs() < 0.01);
/// let halfway = flight.at(0.5); // by distance along the curve, not by parameter
/// assert!((halfway - Vec2::new(50.0, 0.0)).length() < 0.01);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Path {
    /// Bézier control points, 4 per segment.
    segments: Vec<[Vec2; 4]>,
    /// Cumulative arc length at each table sample (segment-major).
    lengths: Vec<f32>,
}

impl Path {
    /// A centripetal Catmull-Rom spline through `points` (at least 2),
    /// passing through each; the ends are held straight. `closed` joins the last
    /// point back to the first.
    pub fn catmull_rom(points: &[Vec2], closed: bool) -> Option<Path> {
        let n = points.len();
        if n < 2 {
            return None;
        }
        let at = |i: isize| -> Vec2 {
            if closed {
                points[i.rem_euclid(n as isize) as usize]
            } else if i < 0 {
                2.0 * points[0] - points[1]
            } else if i as usize >= n {
                2.0 * points[n - 1] - points[n - 2]
            } else {
                points[i as usize]
            }
        };
        let count = if closed { n } else { n - 1 } as isize;
        let segments = (0..count)
            .map(|i| {
                let (p0, p1, p2, p3) = (at(i - 1), at(i), at(i + 1), at(i + 2));
                // Centripetal knots (the square root of the distances): no
                // cusps or loops where points are unevenly spaced, as the
                // uniform spline makes.
                let knot = |a: Vec2, b: Vec2| a.distance(b).sqrt().max(1e-4);
                let (d0, d1, d2) = (knot(p0, p1), knot(p1, p2), knot(p2, p3));
                let t1 = ((p1 - p0) / d0 - (p2 - p0) / (d0 + d1) + (p2 - p1) / d1) * d1;
                let t2 = ((p2 - p1) / d1 - (p3 - p1) / (d1 + d2) + (p3 - p2) / d2) * d1;
                // The segment p1..p2 as a Bézier.
                [p1, p1 + t1 / 3.0, p2 - t2 / 3.0, p2]
            })
            .collect();
        Some(Path::bezier(segments))
    }

    /// A path of cubic Bézier segments, each `[start, control, control,
    /// end]`.
    pub fn bezier(segments: Vec<[Vec2; 4]>) -> Path {
        let mut lengths = Vec::with_capacity(segments.len() * SAMPLES + 1);
        lengths.push(0.0);
        let mut total = 0.0;
        for s in &segments {
            let mut last = s[0];
            for k in 1..=SAMPLES {
                let p = cubic(s, k as f32 / SAMPLES as f32);
                total += p.distance(last);
                lengths.push(total);
                last = p;
            }
        }
        Path { segments, lengths }
    }

    /// Total length.
    pub fn length(&self) -> f32 {
        self.lengths.last().copied().unwrap_or(0.0)
    }

    /// The point `distance` along the path (clamped to its ends).
    pub fn at_distance(&self, distance: f32) -> Vec2 {
        if self.segments.is_empty() {
            return Vec2::ZERO;
        }
        let d = distance.clamp(0.0, self.length());
        // The table interval holding d, then linear within it.
        let i = self
            .lengths
            .partition_point(|&l| l < d)
            .clamp(1, self.lengths.len() - 1);
        let (l0, l1) = (self.lengths[i - 1], self.lengths[i]);
        let f = if l1 > l0 { (d - l0) / (l1 - l0) } else { 0.0 };
        let sample = (i - 1) as f32 + f;
        let seg = ((sample / SAMPLES as f32) as usize).min(self.segments.len() - 1);
        let u = sample / SAMPLES as f32 - seg as f32;
        cubic(&self.segments[seg], u)
    }

    /// The point a fraction `u` of the way along, by distance.
    pub fn at(&self, u: f32) -> Vec2 {
        self.at_distance(u * self.length())
    }

    /// The unit direction of travel a fraction `u` of the way along.
    pub fn direction(&self, u: f32) -> Vec2 {
        let h = 0.5 / (self.segments.len() * SAMPLES) as f32;
        (self.at((u + h).min(1.0)) - self.at((u - h).max(0.0))).normalize_or_zero()
    }
}

fn cubic(s: &[Vec2; 4], t: f32) -> Vec2 {
    let u = 1.0 - t;
    s[0] * (u * u * u) + s[1] * (3.0 * u * u * t) + s[2] * (3.0 * u * t * t) + s[3] * (t * t * t)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Catmull-Rom passes through its points; a straight line is walked
    /// evenly.
    #[test]
    fn through_points_and_straight_lines() {
        let pts = [
            Vec2::new(0.0, 0.0),
            Vec2::new(100.0, 0.0),
            Vec2::new(300.0, 0.0),
        ];
        let p = Path::catmull_rom(&pts, false).unwrap();
        assert!((p.length() - 300.0).abs() < 1e-2);
        assert!(p.at(1.0 / 3.0).distance(Vec2::new(100.0, 0.0)) < 0.05);
        assert!(p.at(0.5).distance(Vec2::new(150.0, 0.0)) < 0.05);
        assert_eq!(p.at(1.0), Vec2::new(300.0, 0.0));
        assert!(Path::catmull_rom(&pts[..1], false).is_none());
    }

    /// Equal parameter steps cover equal distances (within 1%) on a curve
    /// whose control points are unevenly spaced.
    #[test]
    fn constant_speed() {
        // Points round an ellipse, bunched up on one side: walked by the
        // curve's own parameter, speed would vary threefold.
        let pts: Vec<Vec2> = [0.0f32, 20.0, 40.0, 150.0, 260.0]
            .iter()
            .map(|d| Vec2::new(200.0 * d.to_radians().cos(), 100.0 * d.to_radians().sin()))
            .collect();
        let p = Path::catmull_rom(&pts, true).unwrap();
        // Each step's arc, measured as ten chords.
        let arc = |i: usize| -> f32 {
            (0..10)
                .map(|j| {
                    let u = (i * 10 + j) as f32 / 1000.0;
                    p.at(u).distance(p.at(u + 0.001))
                })
                .sum()
        };
        let steps: Vec<f32> = (0..100).map(arc).collect();
        let mean = p.length() / 100.0;
        for (i, s) in steps.iter().enumerate() {
            assert!((s - mean).abs() / mean < 0.01, "step {i}: {s} vs {mean}");
        }
        // Closed: it ends where it starts.
        assert!(p.at(1.0).distance(pts[0]) < 1e-3);
        assert!(p.direction(0.0).length() > 0.99);
    }
}
