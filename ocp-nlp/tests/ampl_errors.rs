//! Malformed and unsupported .nl files give typed errors naming the construct and the byte
//! offset; never panics (see also the fuzz test in ampl_fuzz.rs).

use std::path::PathBuf;

use ocp_nlp::ampl::{read_nl, NlError, ReadOptions};

fn fixture(name: &str) -> Vec<u8> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/nl")
        .join(name);
    std::fs::read(p).expect("fixture")
}

fn text(name: &str) -> String {
    String::from_utf8(fixture(name)).unwrap()
}

fn read(s: &str) -> Result<ocp_nlp::ampl::NlModel, NlError> {
    read_nl(s.as_bytes(), &ReadOptions::default())
}

fn syntax(s: &str) -> (usize, String, String) {
    match read(s) {
        Err(NlError::Syntax {
            offset,
            construct,
            message,
        }) => (offset, construct, message),
        other => panic!("expected a syntax error, got {other:?}"),
    }
}

fn unsupported(s: &str) -> (usize, String) {
    match read(s) {
        Err(NlError::Unsupported {
            offset,
            construct,
            message,
        }) => (offset, format!("{construct}: {message}")),
        other => panic!("expected an unsupported-construct error, got {other:?}"),
    }
}

#[test]
fn every_truncation_is_an_error() {
    // Text: any prefix that loses more than the final newline (a number cut short at the very
    // end could still parse, so the last line's digits are excluded only for the cut at len-1).
    let t = fixture("hs071.nl");
    for k in 0..t.len() - 1 {
        assert!(
            read_nl(&t[..k], &ReadOptions::default()).is_err(),
            "text prefix {k}"
        );
    }
    assert!(read_nl(&t[..t.len() - 1], &ReadOptions::default()).is_err());
    // Binary: every proper prefix.
    let b = fixture("hs071.bin.nl");
    for k in 0..b.len() {
        let e = read_nl(&b[..k], &ReadOptions::default()).expect_err("binary prefix");
        assert!(e.offset().unwrap() <= k, "prefix {k}: {e}");
    }
}

#[test]
fn text_cut_inside_its_last_number_is_truncated() {
    // Cut inside the last number, the file used to read as another problem.
    let mut t = fixture("hs071.nl");
    assert!(t.ends_with(b"3 0\n"));
    t.truncate(t.len() - 2);
    t.extend_from_slice(b"0.25\n");
    assert!(read_nl(&t, &ReadOptions::default()).is_ok());
    let cut = &t[..t.len() - 2];
    let lines = cut.iter().filter(|&&c| c == b'\n').count() + 1;
    match read_nl(cut, &ReadOptions::default()) {
        Err(e @ NlError::Truncated { line, offset }) => {
            assert_eq!(line, lines);
            assert!(offset <= cut.len());
            assert!(e.to_string().contains(&format!("line {lines}")), "{e}");
        }
        other => panic!("expected a truncation error, got {other:?}"),
    }
    // Only the final newline missing: refused too (the last record is not known complete).
    let e = read_nl(&t[..t.len() - 1], &ReadOptions::default()).unwrap_err();
    assert!(matches!(e, NlError::Truncated { .. }), "{e}");
    assert!(read_nl(&t, &ReadOptions::default()).is_ok());
}

#[test]
fn a_header_larger_than_its_file_is_refused_before_allocating() {
    // 9M variables declared in a 9 MB file (a long comment): the b segment alone would need
    // 18 MB. Refused from the header, before the per-variable allocations (about 1.3 GB).
    let t = text("hs071.nl");
    let pad = "x".repeat(9_100_000);
    let big = t.replacen(" 4 2 1 0 1", &format!(" 9000000 2 1 0 1 #{pad}"), 1);
    let started = std::time::Instant::now();
    let (offset, construct, msg) = syntax(&big);
    assert_eq!((offset, construct.as_str()), (0, "header"));
    assert!(
        msg.contains("9000000 variables") && msg.contains("bytes"),
        "{msg}"
    );
    assert!(started.elapsed().as_secs_f64() < 2.0);
}

#[test]
fn wrong_counts() {
    let t = text("hs071.nl");
    // One constraint more than the file holds.
    let e = read(&t.replacen(" 4 2 1 0 1", " 4 3 1 0 1", 1)).unwrap_err();
    assert!(
        e.to_string().contains("r segment") || e.to_string().contains("constraint"),
        "{e}"
    );
    // One variable fewer: an index goes out of range.
    let (_, _, msg) = syntax(&t.replacen(" 4 2 1 0 1", " 3 2 1 0 1", 1));
    assert!(msg.contains("out of range"), "{msg}");
    // Jacobian nonzeros disagree with the J segments.
    let (_, c, msg) = syntax(&t.replacen(" 8 4 \t#", " 9 4 \t#", 1));
    assert!(msg.contains("Jacobian"), "{c}: {msg}");
    // A k segment of the wrong length.
    let (_, c, _) = syntax(&t.replacen("k3\t", "k2\t", 1));
    assert!(c.contains("segment k"), "{c}");
    // A sumlist count larger than its arguments: the next segment key is not an expression.
    let (_, c, msg) = syntax(&t.replacen("o54\t# sumlist\n4", "o54\t# sumlist\n5", 1));
    assert!(
        c.contains("constraint 1") && msg.contains("expected an expression"),
        "{c}: {msg}"
    );
}

#[test]
fn unknown_opcode_names_its_offset() {
    let t = text("hs071.nl");
    let at = t.find("o2\t").unwrap();
    let (offset, construct, msg) = syntax(&t.replacen("o2\t", "o99\t", 1));
    assert_eq!(offset, at);
    assert_eq!(construct, "expression");
    assert!(msg.contains("unknown opcode 99"), "{msg}");
}

#[test]
fn bad_numbers_name_their_offset() {
    let t = text("hs071.nl");
    let bad = t.replacen("0 1 5\t#x[2]", "0 1 5e\t#x[2]", 1);
    let (offset, construct, msg) = syntax(&bad);
    assert_eq!(&bad[offset..offset + 2], "5e");
    assert!(construct.contains("segment b"), "{construct}");
    assert!(msg.contains("bad number `5e`"), "{msg}");
    let (_, c, msg) = syntax(&t.replacen("C1\t", "Cx\t", 1));
    assert!(
        c.contains("segment C") && msg.contains("bad integer"),
        "{c}: {msg}"
    );
    let (_, _, msg) = syntax(&t.replacen("2 25\t", "7 25\t", 1));
    assert!(msg.contains("bound type"), "{msg}");
    let (off, _, msg) = syntax(&t.replacen("x4\t", "q4\t", 1));
    assert!(msg.contains("unknown segment key `q`"), "{msg}");
    assert_eq!(&t[off..off + 2], "x4");
    let e = read("not an nl file").unwrap_err();
    assert!(e.to_string().contains("not an .nl file"), "{e}");
    let e = read("").unwrap_err();
    assert!(e.to_string().contains("end of file"), "{e}");
}

#[test]
fn unsupported_constructs_are_named() {
    let t = text("hs071.nl");
    let (_, m) = unsupported(&t.replacen(" 2 1 0 0 0 0\t#", " 2 1 1 0 0 0\t#", 1));
    assert!(m.contains("complementarity"), "{m}");
    let (_, m) = unsupported(&t.replacen(" 4 2 1 0 1 \t#", " 4 2 1 0 1 1\t#", 1));
    assert!(m.contains("logical constraints"), "{m}");
    let (_, m) = unsupported(&t.replacen(" 0 0 0 1\t#", " 0 1 0 1\t#", 1));
    assert!(m.contains("imported functions"), "{m}");
    // Integer variables: refused, unless relaxed.
    let ints = t.replacen(" 0 0 0 0 0 \t#", " 0 2 0 0 0 \t#", 1);
    let (_, m) = unsupported(&ints);
    assert!(
        m.contains("integer") && m.contains("relax_integrality"),
        "{m}"
    );
    let relaxed = ReadOptions {
        relax_integrality: true,
        ..ReadOptions::default()
    };
    assert!(read_nl(ints.as_bytes(), &relaxed).is_ok());
    // Non-differentiable and logical operators in expressions, at their offsets.
    let at = t.find("o2\t").unwrap();
    let (off, m) = unsupported(&t.replacen("o2\t", "o13\t", 1));
    assert_eq!(off, at);
    assert!(m.contains("floor"), "{m}");
    let (_, m) = unsupported(&t.replacen("o2\t", "o74\t", 1));
    assert!(m.contains("alldiff"), "{m}");
    let (_, m) = unsupported(&t.replacen("o2\t", "o22\t", 1));
    assert!(m.contains("logical operator"), "{m}");
    // Complementarity in the r segment, a logical constraint segment.
    let (_, m) = unsupported(&t.replacen("2 25\t", "5 0 3\t", 1));
    assert!(m.contains("complementarity"), "{m}");
    let (_, m) = unsupported(&t.replacen("C1\t", "L0\t", 1));
    assert!(m.contains("logical constraint"), "{m}");
    let (_, m) = unsupported(&t.replacen("v3\t", "f0 1\t", 1));
    assert!(m.contains("imported function"), "{m}");
    // A binary file of unknown arithmetic.
    let b = fixture("hs071.bin.nl");
    let mut s = b.clone();
    let line6 = String::from_utf8_lossy(&b[..300]).find(" 0 0 1 1").unwrap();
    s[line6 + 5] = b'0';
    match read_nl(&s, &ReadOptions::default()) {
        Err(NlError::Unsupported { message, .. }) => assert!(message.contains("arithmetic")),
        other => panic!("{other:?}"),
    }
}

#[test]
fn deep_nesting_is_refused_not_a_stack_overflow() {
    let mut s = String::from(
        "g3 1 1 0\n 1 0 1 0 0\n 0 1\n 0 0\n 0 1 0\n 0 0 0 1\n 0 0 0 0 0\n 0 1\n 0 0\n 0 0 0 0 0\nO0 0\n",
    );
    for _ in 0..100_000 {
        s += "o16\n";
    }
    s += "v0\nb\n3\nG0 1\n0 0\n";
    let (_, _, msg) = syntax(&s);
    assert!(msg.contains("nested deeper"), "{msg}");
}
