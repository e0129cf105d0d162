use super::*;
use proptest::prelude::*;

const TOL: Real = 1e-9;

fn part_start(p: &DubinsPart) -> Point {
    match p {
        DubinsPart::Line(s) => s.a,
        DubinsPart::Arc(a) => a.start(),
    }
}
fn part_end(p: &DubinsPart) -> Point {
    match p {
        DubinsPart::Line(s) => s.b,
        DubinsPart::Arc(a) => a.end(),
    }
}
fn part_length(p: &DubinsPart) -> Real {
    match p {
        DubinsPart::Line(s) => s.a.dist(s.b),
        DubinsPart::Arc(a) => a.length(),
    }
}
/// Unit tangents at the start and at the end.
fn part_tangents(p: &DubinsPart) -> (Point, Point) {
    match p {
        DubinsPart::Line(s) => {
            let t = (s.b - s.a).normalized().unwrap();
            (t, t)
        }
        DubinsPart::Arc(a) => (
            a.tangent_at(a.start_angle).unwrap(),
            a.tangent_at(a.end_angle).unwrap(),
        ),
    }
}
fn point_at(parts: &[DubinsPart], s: Real) -> Option<Point> {
    let mut left = s;
    for p in parts {
        let l = part_length(p);
        if left <= l {
            let t = left / l;
            return Some(match p {
                DubinsPart::Line(seg) => seg.a.lerp(seg.b, t),
                DubinsPart::Arc(a) => a.eval(t),
            });
        }
        left -= l;
    }
    None
}

/// Headings `x` and `y` agree modulo 2π.
fn same_heading(x: Real, y: Real) -> bool {
    wrap_angle(x - y).abs() < TOL
}

fn close(x: Pose, y: Pose) -> bool {
    x.p.dist(y.p) < TOL && same_heading(x.yaw, y.yaw)
}

/// The checks every path must pass: it ends at `b`; its parts start at the start, end at the
/// end, join with a common tangent, have the path's length, and turn at exactly the radius.
fn check_path(path: &DubinsPath, a: Pose, b: Pose) -> Result<(), String> {
    let end = path.end();
    if !close(end, b) {
        return Err(format!("{} ends at {end:?}, not {b:?}", path.word.name()));
    }
    if path.start != a || !path.lengths.iter().all(|&l| l >= 0.0) {
        return Err(format!("{path:?}"));
    }
    let parts = path.parts();
    let total: Real = parts.iter().map(part_length).sum();
    if (total - path.length()).abs() > TOL {
        return Err(format!("parts measure {total}"));
    }
    if let (Some(first), Some(last)) = (parts.first(), parts.last()) {
        let (t0, t1) = (part_tangents(first).0, part_tangents(last).1);
        if part_start(first).dist(a.p) > TOL || t0.dist(a.heading()) > TOL {
            return Err(format!("first part {first:?} does not leave {a:?}"));
        }
        if part_end(last).dist(b.p) > TOL || t1.dist(b.heading()) > TOL {
            return Err(format!("last part {last:?} does not reach {b:?}"));
        }
    } else if a.p.dist(b.p) > TOL {
        return Err("no parts".into());
    }
    for w in parts.windows(2) {
        let (t0, t1) = (part_tangents(&w[0]).1, part_tangents(&w[1]).0);
        if part_end(&w[0]).dist(part_start(&w[1])) > TOL || t0.dist(t1) > TOL {
            return Err(format!("parts do not join: {w:?}"));
        }
    }
    for p in &parts {
        if let DubinsPart::Arc(arc) = p {
            if arc.radius != path.radius {
                return Err(format!("arc of radius {}", arc.radius));
            }
        }
    }
    Ok(())
}

fn check_all(a: Pose, b: Pose, r: Real) -> Result<Vec<DubinsPath>, String> {
    let paths = dubins_paths(a, b, r);
    for path in &paths {
        check_path(path, a, b)?;
    }
    // LSL and RSR always exist; each word at most once.
    for w in [DubinsWord::Lsl, DubinsWord::Rsr] {
        if !paths.iter().any(|p| p.word == w) {
            return Err(format!("no {}", w.name()));
        }
    }
    for w in DubinsWord::ALL {
        if paths.iter().filter(|p| p.word == w).count() > 1 {
            return Err(format!("{} twice", w.name()));
        }
    }
    // Sorted; the shortest is first and no shorter than the straight line.
    if paths.windows(2).any(|w| w[0].length() > w[1].length()) {
        return Err("not sorted by length".into());
    }
    let best = dubins_shortest(a, b, r).unwrap();
    if best != paths[0] || best.length() < a.p.dist(b.p) - TOL {
        return Err(format!("shortest {best:?}"));
    }
    Ok(paths)
}

fn pose() -> impl Strategy<Value = Pose> {
    (-50.0..50.0f64, -50.0..50.0f64, -10.0..10.0f64).prop_map(|(x, y, yaw)| Pose::new(x, y, yaw))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4000))]
    #[test]
    fn every_word_found_reaches_the_goal(a in pose(), b in pose(), r in 0.05..20.0f64) {
        check_all(a, b, r).map_err(TestCaseError::fail)?;
    }

    // The oracle: drive any word with any piece lengths from `a`; the shortest path to where
    // it ends is no longer, and the same word is found no longer (of equal length for CSC,
    // whose path is unique when its turns are less than a full circle).
    #[test]
    fn no_driven_path_is_shorter_than_the_one_found(
        a in pose(),
        word in 0usize..6,
        t in 0.0..0.999f64, p in 0.0..1.0f64, q in 0.0..0.999f64,
        line in 0.0..40.0f64,
        r in 0.05..20.0f64,
    ) {
        let word = DubinsWord::ALL[word];
        let [_, k2, _] = word.turns();
        let middle = if k2 == 0.0 { line } else { p * TAU * r };
        let driven = DubinsPath { start: a, word, radius: r, lengths: [t * TAU * r, middle, q * TAU * r] };
        let b = driven.end();
        let paths = check_all(a, b, r).map_err(TestCaseError::fail)?;
        let scale = TOL * (1.0 + driven.length());
        prop_assert!(paths[0].length() <= driven.length() + scale);
        let same = paths.iter().find(|x| x.word == word);
        prop_assert!(same.is_some(), "{} not found", word.name());
        let same = same.unwrap();
        prop_assert!(same.length() <= driven.length() + 1e-6 * (1.0 + driven.length()));
        if k2 == 0.0 && t > 1e-6 && q > 1e-6 {
            prop_assert!((same.length() - driven.length()).abs() < 1e-6 * (1.0 + driven.length()),
                "{} {} vs {}", word.name(), same.length(), driven.length());
        }
    }

    #[test]
    fn truncation_and_suffix_split_the_path(a in pose(), b in pose(), r in 0.1..10.0f64, f in 0.0..1.0f64) {
        let path = dubins_shortest(a, b, r).unwrap();
        let s = f * path.length();
        let (head, tail) = (path.truncated(s), path.suffix(s));
        prop_assert!((head.length() - s).abs() < TOL && (tail.length() - (path.length() - s)).abs() < TOL);
        prop_assert!(close(head.end(), path.pose_at(s)));
        prop_assert!(close(tail.start, path.pose_at(s)));
        prop_assert!(close(tail.end(), b));
        // `pose_at` walks the parts: the point at arc length s is on them.
        let on = point_at(&path.parts(), s).unwrap();
        prop_assert!(on.dist(path.pose_at(s).p) < TOL);
    }
}

#[test]
fn the_same_pose_is_reached_by_the_empty_path() {
    for yaw in [0.0, PI, -PI, 3.0 * TAU, 1e-17] {
        let a = Pose::new(3.0, -2.0, yaw);
        let paths = check_all(a, a, 1.5).unwrap();
        assert_eq!(paths[0].length(), 0.0);
        assert!(paths[0].parts().is_empty());
    }
}

#[test]
fn headings_a_full_turn_apart_are_the_same() {
    let a = Pose::new(0.0, 0.0, 0.3);
    let b = Pose::new(10.0, 0.0, 0.3);
    let turned = Pose {
        yaw: 0.3 + TAU,
        ..b
    };
    let (x, y) = (
        dubins_shortest(a, b, 1.0).unwrap(),
        dubins_shortest(a, turned, 1.0).unwrap(),
    );
    assert!((x.length() - y.length()).abs() < 1e-12 && x.word == y.word);
    check_all(a, turned, 1.0).unwrap();
    // Straight ahead: a line alone.
    let c = Pose::new(7.0, 0.0, 0.0);
    let best = dubins_shortest(Pose::new(0.0, 0.0, TAU), c, 2.0).unwrap();
    assert!((best.length() - 7.0).abs() < 1e-12, "{best:?}");
    assert_eq!(best.parts().len(), 1);
}

#[test]
fn circles_exactly_two_radii_apart_keep_their_inner_tangent() {
    // A half turn left from (0, 0) heading +y to (-2, 0) heading -y: the start's left circle
    // and the goal's right circle touch, so LSR exists with an empty line.
    let r = 1.0;
    let a = Pose::new(0.0, 0.0, FRAC_PI_2);
    let b = Pose::new(-2.0, 0.0, -FRAC_PI_2);
    let paths = check_all(a, b, r).unwrap();
    assert!(paths.iter().any(|p| p.word == DubinsWord::Lsr));
    assert!((paths[0].length() - PI).abs() < 1e-12);
    // The two left circles exactly 4r apart: LRL is at its limit and still found.
    let a = Pose::new(0.0, 0.0, 0.0);
    let b = Pose::new(4.0, 0.0, 0.0);
    let paths = check_all(a, b, r).unwrap();
    assert_eq!(paths[0].length(), 4.0);
    let lrl = paths.iter().find(|p| p.word == DubinsWord::Lrl).unwrap();
    assert!((lrl.length() - TAU).abs() < 1e-12);
}

#[test]
fn poses_nearly_alike_need_no_loop() {
    // A heading 1e-15 off must not cost a full circle.
    let a = Pose::new(1.0, 1.0, 0.5);
    for d in [1e-15, -1e-15, 1e-13] {
        let b = Pose::new(1.0, 1.0, 0.5 + d);
        let best = dubins_shortest(a, b, 1.0).unwrap();
        assert!(best.length() < 1e-9, "{best:?}");
        check_path(&best, a, b).unwrap();
    }
}

#[test]
fn bad_input_has_no_path() {
    let a = Pose::new(0.0, 0.0, 0.0);
    let b = Pose::new(1.0, 0.0, 0.0);
    for r in [0.0, -1.0, Real::NAN, Real::INFINITY] {
        assert!(dubins_paths(a, b, r).is_empty());
    }
    assert!(dubins_shortest(a, Pose::new(Real::NAN, 0.0, 0.0), 1.0).is_none());
}

#[test]
fn words_are_named() {
    for w in DubinsWord::ALL {
        assert_eq!(DubinsWord::from_name(&w.name().to_lowercase()), Some(w));
    }
    assert_eq!(DubinsWord::from_name("lss"), None);
}
