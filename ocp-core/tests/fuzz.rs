//! Mutated problem files: the loader never panics or overflows the stack, never holds more
//! than a bounded amount of memory, and every file it accepts builds into a model whose
//! numbers are sound.
//!
//! CI runs a short series; a longer one is
//! `OCP_FUZZ_CASES=20000 cargo test --release -p ocp-core --test fuzz`.

use std::panic::{catch_unwind, AssertUnwindSafe};

use ocp_test_support::{alloc, Lcg};
use std::path::Path;

use ocp_core::{load_str, Bounds, Model, Time};

/// The most a load of one mutated file may hold: the files are a few kilobytes, and
/// nothing in them may make the loader allocate without bound.
const LIMIT: usize = 16 << 20;

#[global_allocator]
static COUNTING: alloc::Counting = alloc::Counting;

/// Fragments that probe the grammar's edges.
const FRAGMENTS: &[&str] = &[
    "(",
    ")",
    "[",
    "]",
    "{",
    "}",
    "=",
    "\"",
    "'",
    ",",
    ".",
    "-",
    "+",
    "*",
    "/",
    "^",
    "\n",
    " ",
    "0",
    "1e400",
    "-1e400",
    "nan",
    "inf",
    "-inf",
    "1e-320",
    "sin(",
    "der(",
    "final(",
    "initial(",
    "x",
    "tf",
    "t0",
    "lower = ",
    "upper = ",
    "equal = ",
    "at = ",
    "guess = ",
    "[[states]]\n",
    "[dynamics]\n",
    "name = \"x\"\n",
    "via = [[0.0, 1.0]]",
    "true",
    "\"zero\"",
    "[1.0, 2.0, 3.0]",
];

/// One random edit of `text`: delete, duplicate, insert, swap lines or truncate.
fn mutate(text: &str, rng: &mut Lcg) -> String {
    let bytes = text.as_bytes();
    let at = rng.below(bytes.len() + 1);
    let mut out: Vec<u8> = match rng.below(5) {
        0 => {
            let end = (at + 1 + rng.below(12)).min(bytes.len());
            [&bytes[..at], &bytes[end..]].concat()
        }
        1 => {
            let end = (at + rng.below(40)).min(bytes.len());
            [&bytes[..end], &bytes[at..]].concat()
        }
        2 => {
            let f = FRAGMENTS[rng.below(FRAGMENTS.len())].repeat(1 + rng.below(3));
            [&bytes[..at], f.as_bytes(), &bytes[at..]].concat()
        }
        3 => {
            let mut lines: Vec<&str> = text.lines().collect();
            let (i, j) = (rng.below(lines.len()), rng.below(lines.len()));
            if !lines.is_empty() {
                lines.swap(i, j);
            }
            lines.join("\n").into_bytes()
        }
        _ => bytes[..at].to_vec(),
    };
    // Keep it text: the loader takes &str.
    out.retain(|b| b.is_ascii());
    String::from_utf8(out).unwrap_or_default()
}

/// The numbers of an accepted model are usable: bounds ordered and not NaN, scales positive and
/// finite, times finite with t0 < tf possible, guesses finite.
fn assert_sound(m: &Model, text: &str) {
    let ordered = |b: &Bounds| !b.lo.is_nan() && !b.hi.is_nan() && b.lo <= b.hi;
    for v in m.grid().chain(&m.parameters) {
        assert!(
            ordered(&v.bounds),
            "bounds of {}: {:?}\n{text}",
            v.name,
            v.bounds
        );
        assert!(
            ordered(&v.initial) && ordered(&v.final_),
            "ends of {}\n{text}",
            v.name
        );
        assert!(
            v.scale.is_finite() && v.scale > 0.0,
            "scale of {}\n{text}",
            v.name
        );
        if let Some(g) = &v.guess {
            assert!(g.value(0.5, 0.5).is_finite(), "guess of {}\n{text}", v.name);
        }
    }
    for t in [m.t0_kind, m.tf_kind] {
        match t {
            Time::Fixed(v) => assert!(v.is_finite(), "{text}"),
            Time::Free { bounds, guess } => {
                assert!(bounds.is_finite() && guess.is_finite(), "{text}")
            }
        }
    }
}

#[test]
fn mutated_problem_files_never_panic_and_accepted_ones_are_sound() {
    let cases: usize = std::env::var("OCP_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(2000);
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/problems");
    let mut seeds: Vec<(String, String)> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .map(|p| {
            (
                p.display().to_string(),
                std::fs::read_to_string(&p).unwrap(),
            )
        })
        .collect();
    seeds.sort();
    assert!(seeds.len() >= 6);
    let mut rng = Lcg(0x0c0ffee);
    let (mut accepted, mut rejected, mut largest) = (0, 0, 0);
    for case in 0..cases {
        let (name, seed) = &seeds[case % seeds.len()];
        let mut text = seed.clone();
        for _ in 0..1 + rng.below(4) {
            text = mutate(&text, &mut rng);
        }
        let (outcome, peak) = alloc::peak_during(|| {
            catch_unwind(AssertUnwindSafe(|| {
                load_str(&text, name).map(|f| f.ocp.build())
            }))
        });
        assert!(
            peak <= LIMIT,
            "case {case}: loading held {peak} bytes\n{text}"
        );
        largest = largest.max(peak);
        match outcome {
            Err(_) => panic!("case {case}: the loader panicked on\n{text}"),
            Ok(Ok(Ok(model))) => {
                assert_sound(&model, &text);
                accepted += 1;
            }
            Ok(Ok(Err(e))) => panic!("case {case}: load_str accepted a model build rejects: {e}"),
            Ok(Err(e)) => {
                assert!(!e.message.is_empty(), "case {case}: an empty message");
                assert!(
                    !e.message.contains("untagged enum"),
                    "case {case}: {e}\n{text}"
                );
                rejected += 1;
            }
        }
    }
    eprintln!(
        "{cases} cases: {accepted} accepted, {rejected} rejected; the largest load held {largest} bytes"
    );
    // Both outcomes occur: the mutations are neither all harmless nor all fatal.
    assert!(
        accepted > cases / 20 && rejected > cases / 20,
        "{accepted} / {rejected}"
    );
}
