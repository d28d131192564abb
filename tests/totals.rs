//! Each lab's number of tests and points, pinned: a grader change that adds,
//! drops or reweighs a test changes this table on purpose, never by accident
//! (a check that returned fewer verdicts would otherwise shrink the maximum).

const TOTALS: &[(&str, usize, f64)] = &[
    ("normal_mapping", 14, 17.0),
    ("normal_map_generation", 15, 22.0),
    ("relief_mapping", 105, 113.0),
    ("planar_mirror", 26, 33.0),
    ("environment_mapping", 24, 29.0),
    ("dynamic_reflections", 20, 25.0),
    ("refraction", 31, 39.0),
    ("glossy_reflections", 28, 37.0),
];

#[test]
fn each_lab_has_its_pinned_tests_and_points() {
    let got: Vec<(&str, usize, f64)> = labs::LABS
        .iter()
        .map(|l| {
            let tests: Vec<_> = framework::lab::probes(*l)
                .into_iter()
                .flat_map(|p| p.tests)
                .collect();
            (
                l.info().name,
                tests.len(),
                tests.iter().map(|t| t.points).sum(),
            )
        })
        .collect();
    assert_eq!(
        got, TOTALS,
        "(lab, tests, points) as declared, against the pinned table"
    );
}
