//! Slender bodies (fuselages, pods, nacelles, hulls) as AVL models them: round cross-sections along
//! a thread line, from a side or top view of the body given as an "airfoil" coordinate file (AVL's
//! `BFILE`): the diameter is the distance between the upper and lower outlines at each station,
//! the thread line their mean. The aerodynamic model of such a body (a line of sources and
//! doublets on the thread line, slender-body theory) is the panel crate's.

use crate::error::{GeometryError, Result};
use crate::spacing::avl_spacer;
use crate::spline::ArcSpline;
use nalgebra::Vector3;

/// A body's outline from a coordinate file, splined in its arc length (as AVL's `GETCAM` splines
/// it): the points run from the tail over one side to the nose and back along the other.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyShape {
    /// The file's title line.
    pub name: String,
    outline: ArcSpline,
    /// Arc length at the nose.
    nose: f64,
}

impl BodyShape {
    /// Reads a coordinate file's text: a title line, then one `x y` pair a line.
    pub fn parse(text: &str) -> Result<Self> {
        let bad = |line: usize, message: String| GeometryError::Coordinates { line, message };
        let mut name = String::new();
        let mut points = Vec::new();
        for (i, line) in text.lines().enumerate() {
            let words: Vec<&str> = line.split_whitespace().collect();
            if words.is_empty() {
                continue;
            }
            let values: Option<Vec<f64>> = words.iter().map(|w| w.parse().ok()).collect();
            match values {
                Some(v) if v.len() == 2 => points.push([v[0], v[1]]),
                _ if points.is_empty() && name.is_empty() => name = line.trim().to_string(),
                _ => return Err(bad(i + 1, format!("expected two numbers, found {:?}", line.trim()))),
            }
        }
        if points.len() < 3 {
            return Err(bad(0, format!("a body outline needs at least 3 points, found {}", points.len())));
        }
        let outline = ArcSpline::new(&points)
            .ok_or_else(|| bad(0, "the outline has a non-finite coordinate or fewer than 2 distinct points".into()))?;
        let nose = outline.leftmost();
        let shape = Self { name, outline, nose };
        shape.check()?;
        Ok(shape)
    }

    /// Each side must run monotonically in x from the nose (a single-valued outline), and the two
    /// sides must not cross.
    fn check(&self) -> Result<()> {
        let end = *self.outline.s.last().expect("two knots at least");
        let x = |s: f64| self.outline.x(s)[0];
        let length = (self.tail_x() - self.nose_x()).abs().max(1e-300);
        for (from, to) in [(self.nose, 0.0), (self.nose, end)] {
            let mut last = x(from);
            for k in 1..=200 {
                let s = from + (to - from) * f64::from(k) / 200.0;
                if x(s) < last - 1e-3 * length {
                    return Err(GeometryError::Coordinates {
                        line: 0,
                        message: format!(
                            "the body outline doubles back in x near x = {:.4}: each side must run from the nose to the tail",
                            x(s)
                        ),
                    });
                }
                last = last.max(x(s));
            }
        }
        for k in 1..100 {
            let x = self.nose_x() + (self.tail_x() - self.nose_x()) * f64::from(k) / 100.0;
            if self.thread_and_thickness(x).1 < -1e-9 * length {
                return Err(GeometryError::Coordinates {
                    line: 0,
                    message: format!("the body's two outlines cross near x = {x:.4} (a negative radius)"),
                });
            }
        }
        Ok(())
    }

    /// The nose's x.
    pub fn nose_x(&self) -> f64 {
        self.outline.x(self.nose)[0]
    }

    /// The tail's x: the middle of the outline's two ends (AVL's trailing-edge point).
    pub fn tail_x(&self) -> f64 {
        let end = *self.outline.s.last().expect("two knots at least");
        0.5 * (self.outline.x(0.0)[0] + self.outline.x(end)[0])
    }

    /// The thread line's ordinate and the thickness (diameter) at station `x`: the mean and the
    /// difference of the first side's and the second side's ordinates there.
    pub fn thread_and_thickness(&self, x: f64) -> (f64, f64) {
        let [first, second] = self.outline.sides_at(x, self.nose);
        (0.5 * (first + second), first - second)
    }
}

/// A slender body's source line: nodes along its thread line and the body's radius at each, in
/// the geometry's axes and lengths.
#[derive(Debug, Clone, PartialEq)]
pub struct SlenderBody {
    /// The body's name.
    pub name: String,
    /// The nodes, nose first.
    pub nodes: Vec<Vector3<f64>>,
    /// The radius at each node.
    pub radii: Vec<f64>,
}

impl SlenderBody {
    /// AVL's source line of a `BODY` with `count` nodes (`Nbody`) and spacing parameter `spacing`
    /// (`Bspace`), its shape scaled and then moved (`SCALE`, `TRANSLATE`): AVL places `Nbody + 1`
    /// stations from nose to tail (`SPACER`), at $x = x_0 + s_x x$, $y = y_0$, $z = z_0 + s_z z_t(x)$
    /// with radius $\sqrt{s_y s_z}\\,t(x)/2$, and its source line runs over the first `Nbody` of them
    /// (its `VSRD` and `BDFORC` leave the interval at the tail out): so do these nodes, so that the
    /// numbers are AVL's.
    pub fn from_avl_shape(
        name: &str,
        shape: &BodyShape,
        count: usize,
        spacing: f64,
        scale: Vector3<f64>,
        translate: Vector3<f64>,
    ) -> Result<Self> {
        if count < 2 {
            return Err(GeometryError::TooFew { name: "body nodes (Nbody)", min: 2, found: count });
        }
        if !(spacing.is_finite() && spacing.abs() <= 3.0) {
            return Err(GeometryError::OutOfRange { name: "Bspace", value: spacing, valid: "−3 … 3" });
        }
        if scale.iter().any(|s| !s.is_finite()) || scale.y * scale.z < 0.0 {
            return Err(GeometryError::OutOfRange {
                name: "body SCALE Yscale·Zscale",
                value: scale.y * scale.z,
                valid: "finite scales whose y and z product is not negative",
            });
        }
        let (nose, tail) = (shape.nose_x(), shape.tail_x());
        let radius_scale = (scale.y * scale.z).sqrt();
        let stations = avl_spacer(count + 1, spacing);
        let (mut nodes, mut radii) = (Vec::with_capacity(count), Vec::with_capacity(count));
        for f in &stations[..count] {
            let x = nose + (tail - nose) * f;
            let (z, t) = shape.thread_and_thickness(x);
            nodes.push(Vector3::new(translate.x + scale.x * x, translate.y, translate.z + scale.z * z));
            radii.push(radius_scale * 0.5 * t.max(0.0));
        }
        Ok(Self { name: name.to_string(), nodes, radii })
    }

    /// The body's image across the plane y = 0, named with `suffix` appended.
    pub fn mirrored(&self, suffix: &str) -> Self {
        Self {
            name: format!("{} {suffix}", self.name),
            nodes: self.nodes.iter().map(|p| Vector3::new(p.x, -p.y, p.z)).collect(),
            radii: self.radii.clone(),
        }
    }

    /// Whether every node lies inside the planform of `lattice`'s panels, within the body's
    /// largest radius of a panel's plane: a body inside a wing rather than one the wing meets.
    pub fn lies_within(&self, lattice: &crate::lattice::Lattice) -> bool {
        let reach = self.radii.iter().fold(0.0f64, |m, r| m.max(*r));
        let inside = |p: &Vector3<f64>| {
            lattice.panels.iter().any(|panel| {
                let c = &panel.corners;
                let n = panel.normal;
                if (p - c[0]).dot(&n).abs() > reach.max(1e-9 * (1.0 + p.norm())) {
                    return false;
                }
                // Inside the quadrilateral seen along its normal: the same side of every edge.
                let sides: Vec<f64> = (0..4).map(|k| (c[(k + 1) % 4] - c[k]).cross(&(p - c[k])).dot(&n)).collect();
                sides.iter().all(|s| *s >= 0.0) || sides.iter().all(|s| *s <= 0.0)
            })
        };
        !self.nodes.is_empty() && self.nodes.iter().all(inside)
    }

    /// The source line's length along its nodes.
    pub fn length(&self) -> f64 {
        self.nodes.windows(2).map(|w| (w[1] - w[0]).norm()).sum()
    }

    /// The volume of the frusta between the nodes.
    pub fn volume(&self) -> f64 {
        self.nodes
            .windows(2)
            .zip(self.radii.windows(2))
            .map(|(p, r)| std::f64::consts::PI * (p[1] - p[0]).norm() * (r[0] * r[0] + r[0] * r[1] + r[1] * r[1]) / 3.0)
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// An outline of a body of revolution with radius $R\sin(\pi x/L)$ (upper side tail to nose,
    /// then the lower side).
    fn spindle(n: usize, radius: f64, length: f64) -> String {
        let mut text = String::from("spindle\n");
        for i in (0..=n).rev() {
            let x = length * (1.0 - (std::f64::consts::PI * i as f64 / (2.0 * n as f64)).cos());
            text.push_str(&format!("{x} {}\n", radius * (std::f64::consts::PI * x / length).sin() + 0.1));
        }
        for i in 1..=n {
            let x = length * (1.0 - (std::f64::consts::PI * i as f64 / (2.0 * n as f64)).cos());
            text.push_str(&format!("{x} {}\n", -radius * (std::f64::consts::PI * x / length).sin() + 0.1));
        }
        text
    }

    #[test]
    fn reads_a_spindle() {
        let shape = BodyShape::parse(&spindle(60, 0.5, 4.0)).unwrap();
        assert_relative_eq!(shape.nose_x(), 0.0, epsilon = 1e-9);
        assert_relative_eq!(shape.tail_x(), 4.0, epsilon = 1e-12);
        for x in [0.3, 1.0, 2.0, 3.5] {
            let (z, t) = shape.thread_and_thickness(x);
            assert_relative_eq!(z, 0.1, epsilon = 1e-6);
            assert_relative_eq!(t, (std::f64::consts::PI * x / 4.0).sin(), epsilon = 2e-4);
        }
        let body = SlenderBody::from_avl_shape(
            "pod",
            &shape,
            20,
            0.0,
            Vector3::new(2.0, 1.0, 1.0),
            Vector3::new(1.0, 0.0, -0.5),
        )
        .unwrap();
        // Twenty of the 21 evenly spaced stations, AVL's source line.
        assert_eq!(body.nodes.len(), 20);
        assert_relative_eq!(body.nodes[19].x, 1.0 + 2.0 * 4.0 * 19.0 / 20.0, epsilon = 1e-9);
        assert_relative_eq!(body.nodes[5].z, -0.4, epsilon = 1e-6);
        // Twice as long: the volume of the spindle of length 8 and radius 0.5, less the last interval.
        let exact = std::f64::consts::PI * 0.25 * 8.0 / 2.0;
        assert!(body.volume() < exact && body.volume() > 0.95 * exact, "{}", body.volume());
        let image = body.mirrored("(YDUP)");
        assert_eq!(image.name, "pod (YDUP)");
    }

    #[test]
    fn refuses_crossing_outlines_and_too_few_nodes() {
        let crossing = "x\n1 -0.1\n0.5 -0.2\n0 0\n0.5 0.2\n1 0.1\n";
        assert!(matches!(BodyShape::parse(crossing), Err(GeometryError::Coordinates { .. })));
        let shape = BodyShape::parse(&spindle(10, 0.5, 1.0)).unwrap();
        let one = SlenderBody::from_avl_shape("b", &shape, 1, 0.0, Vector3::repeat(1.0), Vector3::zeros());
        assert!(matches!(one, Err(GeometryError::TooFew { .. })));
        assert!(BodyShape::parse("title\n0 0\n").is_err());
    }
}
