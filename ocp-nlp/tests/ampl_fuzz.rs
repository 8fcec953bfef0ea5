//! Fuzz-style property test: mutated fixture files (byte changes, insertions, deletions,
//! truncations) never panic the reader; what reads successfully also compiles and evaluates
//! without panicking, every error's offset lies inside the file, and reading never holds more
//! memory than the reader's limit.

use std::path::PathBuf;

use ocp_ad::Function;
use ocp_nlp::ampl::{read_nl, ReadOptions};
use proptest::prelude::*;

use ocp_test_support::alloc;

#[global_allocator]
static COUNTING: alloc::Counting = alloc::Counting;

/// The reader's memory limit in these tests: a mutated header may declare millions of
/// variables in a file of a few kilobytes; the reader must refuse it, not allocate it.
const LIMIT: u64 = 16 << 20;

fn fixture(name: &str) -> Vec<u8> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/nl")
        .join(name);
    std::fs::read(p).expect("fixture")
}

#[derive(Debug, Clone)]
enum Mutation {
    Set(usize, u8),
    Insert(usize, u8),
    Delete(usize, usize),
    Truncate(usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    // Bytes drawn mostly from the format's own alphabet, so mutations reach deep code paths.
    let byte = prop_oneof![
        3 => prop::sample::select(b"0123456789-.eo nvCOVJGbrkxdSL#\n\t".to_vec()),
        1 => any::<u8>(),
    ];
    prop_oneof![
        4 => (any::<usize>(), byte.clone()).prop_map(|(i, b)| Mutation::Set(i, b)),
        2 => (any::<usize>(), byte).prop_map(|(i, b)| Mutation::Insert(i, b)),
        2 => (any::<usize>(), 1usize..16).prop_map(|(i, n)| Mutation::Delete(i, n)),
        1 => any::<usize>().prop_map(Mutation::Truncate),
    ]
}

fn apply(mut data: Vec<u8>, muts: &[Mutation]) -> Vec<u8> {
    for m in muts {
        let len = data.len().max(1);
        match *m {
            Mutation::Set(i, b) => {
                if !data.is_empty() {
                    data[i % len] = b;
                }
            }
            Mutation::Insert(i, b) => data.insert(i % (data.len() + 1), b),
            Mutation::Delete(i, n) => {
                let s = i % len;
                let e = (s + n).min(data.len());
                data.drain(s.min(data.len())..e);
            }
            Mutation::Truncate(i) => data.truncate(i % len),
        }
    }
    data
}

fn exercise(data: &[u8]) {
    let opts = ReadOptions {
        max_memory: LIMIT,
        ..ReadOptions::default()
    };
    let (read, peak) = alloc::peak_during(|| read_nl(data, &opts));
    assert!(
        peak as u64 <= LIMIT,
        "reading held {peak} bytes, above the limit of {LIMIT}"
    );
    match read {
        Ok(m) => {
            let mut outs: Vec<_> = m.objectives.iter().map(|o| o.expr.clone()).collect();
            outs.extend(m.constraints.iter().cloned());
            let f = Function::new("fuzz", &m.x, &outs).expect("inputs are the model's symbols");
            let _ = f.eval(&m.x0);
        }
        Err(e) => {
            if let Some(off) = e.offset() {
                assert!(off <= data.len(), "{e}: offset beyond {} bytes", data.len());
            }
            assert!(!e.to_string().is_empty());
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn mutated_text_fixtures_never_panic(
        which in 0usize..4,
        muts in prop::collection::vec(mutation(), 1..6),
    ) {
        let name = ["hs071.nl", "opcodes.nl", "hs113.nl", "circle_small.nl"][which];
        exercise(&apply(fixture(name), &muts));
    }

    #[test]
    fn mutated_binary_fixtures_never_panic(
        which in 0usize..4,
        muts in prop::collection::vec(mutation(), 1..6),
    ) {
        let name = ["hs071.bin.nl", "opcodes.bin.nl", "hs113.bin.nl", "circle_small.bin.nl"][which];
        exercise(&apply(fixture(name), &muts));
    }
}
