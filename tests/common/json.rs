//! A minimal JSON reader for the reference data of `tests/data/*_reference.json`: objects, arrays,
//! strings without escapes beyond `\" \\ \/`, numbers, `true`/`false`/`null`. Enough for the
//! Python generators' output (no serde dependency); any surprise is a panic with a position.
//! Included by the reference tests with `#[path = "common/json.rs"] mod json;`.

// Each test binary uses a different subset of the accessors.
#![allow(dead_code)]

use std::collections::BTreeMap;

/// A parsed JSON value.
#[derive(Debug, Clone)]
pub enum Json {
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

/// Parses a whole document; panics on malformed input.
pub fn parse_json(text: &str) -> Json {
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
    pub fn get(&self, key: &str) -> &Json {
        match self {
            Json::Obj(m) => m.get(key).unwrap_or_else(|| panic!("missing key {key:?}")),
            _ => panic!("not an object (looking for {key:?})"),
        }
    }
    pub fn num(&self) -> f64 {
        match self {
            Json::Num(v) => *v,
            other => panic!("not a number: {other:?}"),
        }
    }
    pub fn count(&self) -> u64 {
        let v = self.num();
        assert!(v >= 0.0 && v.fract() == 0.0 && v < 9e15, "not a count: {v}");
        v as u64
    }
    pub fn str(&self) -> &str {
        match self {
            Json::Str(s) => s,
            other => panic!("not a string: {other:?}"),
        }
    }
    pub fn arr(&self) -> &[Json] {
        match self {
            Json::Arr(a) => a,
            other => panic!("not an array: {other:?}"),
        }
    }
    pub fn nums(&self) -> Vec<f64> {
        self.arr().iter().map(Json::num).collect()
    }
}
