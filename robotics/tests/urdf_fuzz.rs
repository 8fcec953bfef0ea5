//! Mutated URDFs: the loader never panics or overflows the stack, never holds more than a
//! bounded amount of memory, and every robot it accepts has finite dynamics (mass matrix and
//! gravity torques at rest).
//!
//! CI runs a short series; a longer one is
//! `OCP_FUZZ_CASES=20000 cargo test --release -p robotics --test urdf_fuzz`.

use std::panic::{catch_unwind, AssertUnwindSafe};

use ocp_test_support::{alloc, Lcg};

use robotics::dynamics::{gravity_torques, mass_matrix};
use robotics::model::Chain;
use robotics::models::M16IB20_URDF;

/// The most a load of one mutated file may hold: the files are a few kilobytes, and
/// nothing in them may make the loader allocate without bound.
const LIMIT: usize = 16 << 20;

#[global_allocator]
static COUNTING: alloc::Counting = alloc::Counting;

/// Fragments that probe the loader: bad numbers, broken and nested markup, renamed links.
const FRAGMENTS: &[&str] = &[
    "nan",
    "inf",
    "-inf",
    "-1",
    "0",
    "1e400",
    "-0.5",
    "\"",
    "<",
    ">",
    "/>",
    "</link>",
    "<link name=\"link_1\"/>",
    "<joint name=\"joint_1\" type=\"revolute\">",
    "link_",
    "x",
    "<inertial>",
    "<mass value=\"-1\"/>",
    " ",
    "type=\"prismatic\"",
    "<a><a><a>",
];

/// One random edit: delete, duplicate, insert a fragment, or truncate.
fn mutate(text: &str, rng: &mut Lcg) -> String {
    let b = text.as_bytes();
    let at = rng.below(b.len() + 1);
    let out: Vec<u8> = match rng.below(4) {
        0 => [&b[..at], &b[(at + 1 + rng.below(8)).min(b.len())..]].concat(),
        1 => [&b[..(at + rng.below(60)).min(b.len())], &b[at..]].concat(),
        2 => {
            let f = FRAGMENTS[rng.below(FRAGMENTS.len())];
            [&b[..at], f.as_bytes(), &b[at..]].concat()
        }
        _ => b[..at].to_vec(),
    };
    String::from_utf8_lossy(&out).into_owned()
}

#[test]
fn mutated_urdfs_never_panic_and_accepted_robots_have_finite_dynamics() {
    let cases: usize = std::env::var("OCP_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(600);
    let mut rng = Lcg(0x5eed_0bad);
    let (mut accepted, mut rejected, mut largest) = (0, 0, 0);
    for case in 0..cases {
        let mut text = M16IB20_URDF.to_string();
        for _ in 0..1 + rng.below(3) {
            text = mutate(&text, &mut rng);
        }
        let (outcome, peak) = alloc::peak_during(|| {
            catch_unwind(AssertUnwindSafe(|| {
                Chain::from_urdf_str(&text, "tool0").map(|chain| {
                    let q = vec![0.0; chain.dof()];
                    (mass_matrix(&chain, &q), gravity_torques(&chain, &q))
                })
            }))
        });
        assert!(
            peak <= LIMIT,
            "case {case}: loading held {peak} bytes\n{text}"
        );
        largest = largest.max(peak);
        match outcome {
            Err(_) => panic!("case {case}: the loader panicked on\n{text}"),
            Ok(Ok((m, g))) => {
                let m = m.unwrap_or_else(|e| panic!("case {case}: mass matrix: {e}\n{text}"));
                let g = g.unwrap_or_else(|e| panic!("case {case}: gravity: {e}\n{text}"));
                assert!(
                    m.iter().flatten().chain(&g).all(|v| v.is_finite()),
                    "case {case}: non-finite dynamics from an accepted URDF\n{text}"
                );
                accepted += 1;
            }
            Ok(Err(e)) => {
                assert!(!e.to_string().is_empty(), "case {case}: an empty message");
                rejected += 1;
            }
        }
    }
    eprintln!(
        "{cases} cases: {accepted} accepted, {rejected} rejected; the largest load held {largest} bytes"
    );
    assert!(
        accepted > cases / 20 && rejected > cases / 20,
        "{accepted} / {rejected}"
    );
}
