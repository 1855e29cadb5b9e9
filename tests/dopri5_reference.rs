//! The generic integrator against Hairer's DOPRI5 on classic problems, step for step.
//!
//! `tests/data/dopri5_reference.json` holds runs of the reference code (scipy's translation of
//! Hairer's `dopri5.f`, written by `tests/python/make_dopri5_reference.py` and kept current by
//! `tests/python/test_dopri5_reference.py`): the Arenstorf orbit and Van der Pol's equation (mu =
//! 1, and Hairer's scaled `dr_dopri5` form with eps = 1e-3) at several tolerances. With the same
//! options (`Options::default()` is `dopri5.f`'s defaults) a faithful DOPRI5 must make exactly
//! the same steps: the counters `NFCN` (f0 and the `HINIT` evaluation included), `NSTEP`,
//! `NACCPT` and `NREJCT` must be equal, and the end states agree to the rounding differences of
//! two implementations, amplified by the problem (see `END_STATE_TOL`).
//!
//! The JSON is read by a small hand-written parser (no serde dependency).

use std::collections::BTreeMap;

use stickslip::ode::{self, Options, Output, System};

/// Relative agreement of the end states, `|ours - ref| <= END_STATE_TOL * max(1, |ref|)`.
///
/// Identical step sequences leave only rounding differences (the order of the floating-point
/// operations in a stage is not the same in both codes), which the problems amplify: most for
/// the Arenstorf orbit, whose close approaches to the moon magnify perturbations by ~1e4-1e5.
const END_STATE_TOL: f64 = 1e-9;

// ------------------------------------------------------------------------------------------------
// The problems, with exactly the arithmetic of the Python generator (same bits on IEEE doubles).

struct Arenstorf {
    mu: f64,
}

impl System for Arenstorf {
    fn dim(&self) -> usize {
        4
    }
    fn rhs(&self, _t: f64, y: &[f64], f: &mut [f64]) {
        let mu = self.mu;
        let mup = 1.0 - mu;
        let mut r1 = (y[0] + mu) * (y[0] + mu) + y[1] * y[1];
        r1 *= r1.sqrt();
        let mut r2 = (y[0] - mup) * (y[0] - mup) + y[1] * y[1];
        r2 *= r2.sqrt();
        f[0] = y[2];
        f[1] = y[3];
        f[2] = y[0] + 2.0 * y[3] - mup * (y[0] + mu) / r1 - mu * (y[0] - mup) / r2;
        f[3] = y[1] - 2.0 * y[2] - mup * y[1] / r1 - mu * y[1] / r2;
    }
}

struct VanDerPol {
    mu: f64,
}

impl System for VanDerPol {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, y: &[f64], f: &mut [f64]) {
        f[0] = y[1];
        f[1] = self.mu * (1.0 - y[0] * y[0]) * y[1] - y[0];
    }
}

/// Hairer's `FVPOL`: `y2' = ((1 - y1^2) y2 - y1) / eps`.
struct VanDerPolScaled {
    eps: f64,
}

impl System for VanDerPolScaled {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, y: &[f64], f: &mut [f64]) {
        f[0] = y[1];
        f[1] = ((1.0 - y[0] * y[0]) * y[1] - y[0]) / self.eps;
    }
}

// ------------------------------------------------------------------------------------------------
// A minimal JSON reader: objects, arrays, strings without escapes beyond \" \\ \/, numbers,
// true/false/null. Enough for the generator's output; any surprise is a panic with a position.

#[derive(Debug, Clone)]
enum Json {
    Null,
    Bool(bool),
    Num(f64),
    Str(String),
    Arr(Vec<Json>),
    Obj(BTreeMap<String, Json>),
}

struct Parser<'a> {
    s: &'a [u8],
    i: usize,
}

impl Parser<'_> {
    fn fail(&self, what: &str) -> ! {
        panic!("JSON parse error at byte {}: {what}", self.i)
    }
    fn ws(&mut self) {
        while self.i < self.s.len() && self.s[self.i].is_ascii_whitespace() {
            self.i += 1;
        }
    }
    fn eat(&mut self, c: u8) {
        self.ws();
        if self.s.get(self.i) != Some(&c) {
            self.fail(&format!("expected '{}'", c as char));
        }
        self.i += 1;
    }
    fn literal(&mut self, word: &str, value: Json) -> Json {
        if self.s[self.i..].starts_with(word.as_bytes()) {
            self.i += word.len();
            value
        } else {
            self.fail(&format!("expected {word}"))
        }
    }
    fn string(&mut self) -> String {
        self.eat(b'"');
        let mut out = String::new();
        loop {
            match self.s.get(self.i) {
                None => self.fail("unterminated string"),
                Some(b'"') => {
                    self.i += 1;
                    return out;
                }
                Some(b'\\') => {
                    let c = match self.s.get(self.i + 1) {
                        Some(b'"') => '"',
                        Some(b'\\') => '\\',
                        Some(b'/') => '/',
                        _ => self.fail("unsupported escape"),
                    };
                    out.push(c);
                    self.i += 2;
                }
                Some(_) => {
                    // Multi-byte UTF-8 sequences are copied byte by byte until the next quote.
                    let start = self.i;
                    while !matches!(self.s.get(self.i), None | Some(b'"') | Some(b'\\')) {
                        self.i += 1;
                    }
                    out.push_str(std::str::from_utf8(&self.s[start..self.i]).expect("UTF-8"));
                }
            }
        }
    }
    fn number(&mut self) -> f64 {
        let start = self.i;
        while matches!(self.s.get(self.i), Some(c) if b"+-0123456789.eE".contains(c)) {
            self.i += 1;
        }
        let text = std::str::from_utf8(&self.s[start..self.i]).expect("ASCII");
        // Rust's float parser rounds correctly, so Python's repr() round-trips exactly.
        text.parse()
            .unwrap_or_else(|_| self.fail(&format!("bad number {text:?}")))
    }
    fn value(&mut self) -> Json {
        self.ws();
        match self.s.get(self.i) {
            Some(b'{') => {
                self.i += 1;
                let mut map = BTreeMap::new();
                self.ws();
                if self.s.get(self.i) == Some(&b'}') {
                    self.i += 1;
                    return Json::Obj(map);
                }
                loop {
                    self.ws();
                    let key = self.string();
                    self.eat(b':');
                    map.insert(key, self.value());
                    self.ws();
                    match self.s.get(self.i) {
                        Some(b',') => self.i += 1,
                        Some(b'}') => {
                            self.i += 1;
                            return Json::Obj(map);
                        }
                        _ => self.fail("expected ',' or '}'"),
                    }
                }
            }
            Some(b'[') => {
                self.i += 1;
                let mut items = Vec::new();
                self.ws();
                if self.s.get(self.i) == Some(&b']') {
                    self.i += 1;
                    return Json::Arr(items);
                }
                loop {
                    items.push(self.value());
                    self.ws();
                    match self.s.get(self.i) {
                        Some(b',') => self.i += 1,
                        Some(b']') => {
                            self.i += 1;
                            return Json::Arr(items);
                        }
                        _ => self.fail("expected ',' or ']'"),
                    }
                }
            }
            Some(b'"') => Json::Str(self.string()),
            Some(b't') => self.literal("true", Json::Bool(true)),
            Some(b'f') => self.literal("false", Json::Bool(false)),
            Some(b'n') => self.literal("null", Json::Null),
            Some(_) => Json::Num(self.number()),
            None => self.fail("unexpected end"),
        }
    }
}

fn parse_json(text: &str) -> Json {
    let mut p = Parser {
        s: text.as_bytes(),
        i: 0,
    };
    let v = p.value();
    p.ws();
    if p.i != p.s.len() {
        p.fail("trailing characters");
    }
    v
}

impl Json {
    fn get(&self, key: &str) -> &Json {
        match self {
            Json::Obj(m) => m.get(key).unwrap_or_else(|| panic!("missing key {key:?}")),
            _ => panic!("not an object (looking for {key:?})"),
        }
    }
    fn num(&self) -> f64 {
        match self {
            Json::Num(v) => *v,
            other => panic!("not a number: {other:?}"),
        }
    }
    fn count(&self) -> u64 {
        let v = self.num();
        assert!(v >= 0.0 && v.fract() == 0.0 && v < 9e15, "not a count: {v}");
        v as u64
    }
    fn str(&self) -> &str {
        match self {
            Json::Str(s) => s,
            other => panic!("not a string: {other:?}"),
        }
    }
    fn arr(&self) -> &[Json] {
        match self {
            Json::Arr(a) => a,
            other => panic!("not an array: {other:?}"),
        }
    }
    fn nums(&self) -> Vec<f64> {
        self.arr().iter().map(Json::num).collect()
    }
}

#[test]
fn json_reader_reads_what_the_generator_writes() {
    let v = parse_json(
        r#" {"a": [1, -2.5e-3, 1e-07, 17.065216560157964], "b": {"c": "x\"y"}, "d": [],
             "e": true, "f": null, "g": -2.0015851063790824} "#,
    );
    assert_eq!(
        v.get("a").nums(),
        vec![1.0, -2.5e-3, 1e-7, 17.065_216_560_157_964]
    );
    assert_eq!(v.get("b").get("c").str(), "x\"y");
    assert!(v.get("d").arr().is_empty());
    assert!(matches!(v.get("e"), Json::Bool(true)));
    assert!(matches!(v.get("f"), Json::Null));
    assert_eq!(v.get("g").num(), -2.001_585_106_379_082_4);
}

// ------------------------------------------------------------------------------------------------

fn reference() -> Json {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/dopri5_reference.json"
    );
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    parse_json(&text)
}

fn system(problem: &str, param: f64) -> Box<dyn System> {
    match problem {
        "arenstorf" => Box::new(Arenstorf { mu: param }),
        "van_der_pol" => Box::new(VanDerPol { mu: param }),
        "van_der_pol_scaled" => Box::new(VanDerPolScaled { eps: param }),
        other => panic!("unknown problem {other:?} in the reference file"),
    }
}

#[test]
fn counts_and_end_states_match_hairers_dopri5() {
    let data = reference();
    let cases = data.get("cases").arr();
    assert!(
        cases.len() >= 6,
        "reference file has only {} cases",
        cases.len()
    );
    let mut problems = Vec::new();
    let mut mismatches = Vec::new();
    for case in cases {
        let problem = case.get("problem").str();
        let sys = system(problem, case.get("param").num());
        let (rtol, atol) = (case.get("rtol").num(), case.get("atol").num());
        let t_end = case.get("t_end").num();
        let y0 = case.get("y0").nums();
        let opts = Options {
            rtol: vec![rtol],
            atol: vec![atol],
            ..Options::default()
        };
        let sol = ode::solve(
            sys.as_ref(),
            (0.0, t_end),
            &y0,
            &opts,
            &Output::Steps,
            &[],
            false,
            &mut || false,
        )
        .expect("valid input");
        assert!(sol.success(), "{problem} rtol={rtol:e}: {:?}", sol.outcome);
        assert_eq!(*sol.t.last().unwrap(), t_end);
        let st = sol.stats;
        let label = format!("{problem} rtol={rtol:e} atol={atol:e}");
        let counters = [
            ("n_rhs (NFCN)", st.n_rhs, case.get("n_rhs").count()),
            (
                "n_accepted (NACCPT)",
                st.n_accepted,
                case.get("n_accepted").count(),
            ),
            ("n_steps (NSTEP)", st.n_steps, case.get("n_steps").count()),
            (
                "n_rejected (NREJCT)",
                st.n_rejected,
                case.get("n_rejected").count(),
            ),
        ];
        for (name, ours, theirs) in counters {
            if ours != theirs {
                mismatches.push(format!("{label}: {name} ours {ours} vs reference {theirs}"));
            }
        }
        let y_ref = case.get("y_end").nums();
        let y_ours = sol.y_last().unwrap();
        let rel = y_ours
            .iter()
            .zip(&y_ref)
            .map(|(a, b)| (a - b).abs() / b.abs().max(1.0))
            .fold(0.0, f64::max);
        eprintln!("{label}: {st}; end state rel. diff {rel:.2e}");
        if rel > END_STATE_TOL {
            mismatches.push(format!(
                "{label}: end state differs by {rel:.2e} (ours {y_ours:?}, reference {y_ref:?})"
            ));
        }
        problems.push(problem.to_owned());
    }
    for needed in ["arenstorf", "van_der_pol", "van_der_pol_scaled"] {
        assert!(problems.iter().any(|p| p == needed), "no {needed} case");
    }
    assert!(mismatches.is_empty(), "{}", mismatches.join("\n"));
}
