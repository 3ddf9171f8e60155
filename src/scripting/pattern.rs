//! `string.find`, `string.match`, `string.gmatch` and `string.gsub` with a
//! pattern matcher that counts its steps against the instruction budget.
//!
//! Lua's own matcher runs in C, where the count hook cannot interrupt it, and
//! backtracks exponentially on patterns such as `(.-)(.-)(.-)…x` over a long
//! subject: one call can hang the vehicle. This is a port of the matcher of
//! Lua 5.4's `lstrlib.c` (same syntax, same results: classes, sets, `%b`,
//! `%f`, back references, position captures, at most 32 captures, at most 200
//! nested matches) in which every match attempt and every repetition step costs
//! one instruction of the budget ([`super::limits::Budget`]). A pattern that
//! runs out of budget stops the call with `instruction budget of N exceeded`,
//! as a Lua loop would. Plain `find` uses a linear-time substring search.
//! `gsub`'s result is held to the heap's memory limit.
//!
//! ## Reference
//! R. Ierusalimschy, L. H. de Figueiredo, W. Celes, *Lua 5.4 Reference
//! Manual*, §6.4.1 (patterns); the algorithm is `lstrlib.c` of Lua 5.4.

use std::sync::Arc;

use mlua::{Lua, MultiValue, String as LuaString, Table, Value};

use super::limits::{Budget, HOST_CALL};
use super::sandbox::located;

/// Most captures in one pattern (`LUA_MAXCAPTURES`).
const MAX_CAPTURES: usize = 32;
/// Most nested match calls (`MAXCCALLS` of `lstrlib.c`).
const MAX_DEPTH: u32 = 200;
const CAP_UNFINISHED: isize = -1;
const CAP_POSITION: isize = -2;
/// Bytes copied per instruction charged.
const BYTES_PER_STEP: usize = 256;
/// Bytes of subject a plain `find` scans per instruction charged.
const SCAN_BYTES_PER_STEP: usize = 16;
/// Characters Lua treats as pattern syntax (a find without them is plain).
const SPECIALS: &[u8] = b"^$*+?.([%-";

enum Fail {
    /// A malformed pattern or a bad capture: Lua's message.
    Pattern(String),
    /// The instruction budget or the watchdog ran out.
    Budget,
}

type Step<T> = Result<T, Fail>;

struct Matcher<'a> {
    src: &'a [u8],
    pat: &'a [u8],
    depth: u32,
    level: usize,
    capture: [(usize, isize); MAX_CAPTURES],
    /// Steps left before the budget is exhausted.
    steps: i64,
    /// Steps taken, charged to the budget when the call ends.
    used: i64,
}

impl<'a> Matcher<'a> {
    fn new(src: &'a [u8], pat: &'a [u8], budget: &Budget) -> Self {
        Self {
            src,
            pat,
            depth: MAX_DEPTH,
            level: 0,
            capture: [(0, 0); MAX_CAPTURES],
            steps: budget.remaining(),
            used: 0,
        }
    }

    fn reset(&mut self) {
        self.level = 0;
        self.depth = MAX_DEPTH;
    }

    fn tick(&mut self, n: i64) -> Step<()> {
        self.steps -= n;
        self.used += n;
        if self.steps < 0 {
            Err(Fail::Budget)
        } else {
            Ok(())
        }
    }

    /// The pattern byte at `i`, 0 past the end (C reads the terminator).
    fn p(&self, i: usize) -> u8 {
        self.pat.get(i).copied().unwrap_or(0)
    }

    /// The subject byte at `i`, 0 past the end.
    fn s(&self, i: usize) -> u8 {
        self.src.get(i).copied().unwrap_or(0)
    }

    fn class_end(&self, mut p: usize) -> Step<usize> {
        let c = self.pat[p];
        p += 1;
        match c {
            b'%' => {
                if p >= self.pat.len() {
                    return Err(pattern("malformed pattern (ends with '%')"));
                }
                Ok(p + 1)
            }
            b'[' => {
                if self.p(p) == b'^' {
                    p += 1;
                }
                loop {
                    if p >= self.pat.len() {
                        return Err(pattern("malformed pattern (missing ']')"));
                    }
                    let c = self.pat[p];
                    p += 1;
                    if c == b'%' && p < self.pat.len() {
                        p += 1;
                    }
                    if self.p(p) == b']' {
                        return Ok(p + 1);
                    }
                }
            }
            _ => Ok(p),
        }
    }

    /// Does `c` belong to the set `[...]` from `p` (the `[`) to `ec` (the `]`)?
    fn bracket(&self, c: u8, mut p: usize, ec: usize) -> bool {
        let mut sig = true;
        if self.p(p + 1) == b'^' {
            sig = false;
            p += 1;
        }
        loop {
            p += 1;
            if p >= ec {
                return !sig;
            }
            if self.pat[p] == b'%' {
                p += 1;
                if class(c, self.p(p)) {
                    return sig;
                }
            } else if self.p(p + 1) == b'-' && p + 2 < ec {
                p += 2;
                if self.pat[p - 2] <= c && c <= self.pat[p] {
                    return sig;
                }
            } else if self.pat[p] == c {
                return sig;
            }
        }
    }

    fn single(&self, s: usize, p: usize, ep: usize) -> bool {
        if s >= self.src.len() {
            return false;
        }
        let c = self.src[s];
        match self.pat[p] {
            b'.' => true,
            b'%' => class(c, self.p(p + 1)),
            b'[' => self.bracket(c, p, ep - 1),
            x => x == c,
        }
    }

    fn balance(&mut self, s: usize, p: usize) -> Step<Option<usize>> {
        if p + 1 >= self.pat.len() {
            return Err(pattern("malformed pattern (missing arguments to '%b')"));
        }
        if s >= self.src.len() || self.src[s] != self.pat[p] {
            return Ok(None);
        }
        let (b, e) = (self.pat[p], self.pat[p + 1]);
        let mut open = 1;
        for i in s + 1..self.src.len() {
            self.tick(1)?;
            let c = self.src[i];
            if c == e {
                open -= 1;
                if open == 0 {
                    return Ok(Some(i + 1));
                }
            } else if c == b {
                open += 1;
            }
        }
        Ok(None)
    }

    fn max_expand(&mut self, s: usize, p: usize, ep: usize) -> Step<Option<usize>> {
        let mut i = 0;
        while self.single(s + i, p, ep) {
            self.tick(1)?;
            i += 1;
        }
        loop {
            if let Some(r) = self.run(s + i, ep + 1)? {
                return Ok(Some(r));
            }
            if i == 0 {
                return Ok(None);
            }
            i -= 1;
        }
    }

    fn min_expand(&mut self, mut s: usize, p: usize, ep: usize) -> Step<Option<usize>> {
        loop {
            if let Some(r) = self.run(s, ep + 1)? {
                return Ok(Some(r));
            }
            if self.single(s, p, ep) {
                s += 1;
            } else {
                return Ok(None);
            }
        }
    }

    fn start_capture(&mut self, s: usize, p: usize, what: isize) -> Step<Option<usize>> {
        if self.level >= MAX_CAPTURES {
            return Err(pattern("too many captures"));
        }
        self.capture[self.level] = (s, what);
        self.level += 1;
        let r = self.run(s, p)?;
        if r.is_none() {
            self.level -= 1;
        }
        Ok(r)
    }

    fn end_capture(&mut self, s: usize, p: usize) -> Step<Option<usize>> {
        let l = (0..self.level)
            .rev()
            .find(|&l| self.capture[l].1 == CAP_UNFINISHED)
            .ok_or_else(|| pattern("invalid pattern capture"))?;
        self.capture[l].1 = (s - self.capture[l].0) as isize;
        let r = self.run(s, p)?;
        if r.is_none() {
            self.capture[l].1 = CAP_UNFINISHED;
        }
        Ok(r)
    }

    fn back_reference(&mut self, s: usize, digit: u8) -> Step<Option<usize>> {
        let l = digit as isize - b'1' as isize;
        if l < 0 || l as usize >= self.level || self.capture[l as usize].1 == CAP_UNFINISHED {
            return Err(Fail::Pattern(format!("invalid capture index %{}", l + 1)));
        }
        let (init, len) = self.capture[l as usize];
        if len < 0 {
            return Ok(None);
        }
        let len = len as usize;
        self.tick((len / BYTES_PER_STEP) as i64)?;
        let same = self.src.len() - s >= len && self.src[init..init + len] == self.src[s..s + len];
        Ok(same.then_some(s + len))
    }

    /// `match` of `lstrlib.c`: the end of the match of `pat[p..]` at `src[s..]`.
    fn run(&mut self, mut s: usize, mut p: usize) -> Step<Option<usize>> {
        if self.depth == 0 {
            return Err(pattern("pattern too complex"));
        }
        self.depth -= 1;
        self.tick(1)?;
        let end = loop {
            if p == self.pat.len() {
                break Some(s);
            }
            match self.pat[p] {
                b'(' => {
                    break if self.p(p + 1) == b')' {
                        self.start_capture(s, p + 2, CAP_POSITION)?
                    } else {
                        self.start_capture(s, p + 1, CAP_UNFINISHED)?
                    };
                }
                b')' => break self.end_capture(s, p + 1)?,
                b'$' if p + 1 == self.pat.len() => break (s == self.src.len()).then_some(s),
                b'%' if self.p(p + 1) == b'b' => match self.balance(s, p + 2)? {
                    Some(e) => {
                        s = e;
                        p += 4;
                    }
                    None => break None,
                },
                b'%' if self.p(p + 1) == b'f' => {
                    p += 2;
                    if self.p(p) != b'[' {
                        return Err(pattern("missing '[' after '%f' in pattern"));
                    }
                    let ep = self.class_end(p)?;
                    let previous = if s == 0 { 0 } else { self.s(s - 1) };
                    if !self.bracket(previous, p, ep - 1) && self.bracket(self.s(s), p, ep - 1) {
                        p = ep;
                    } else {
                        break None;
                    }
                }
                b'%' if self.p(p + 1).is_ascii_digit() => {
                    match self.back_reference(s, self.p(p + 1))? {
                        Some(e) => {
                            s = e;
                            p += 2;
                        }
                        None => break None,
                    }
                }
                _ => {
                    let ep = self.class_end(p)?;
                    let suffix = self.p(ep);
                    if !self.single(s, p, ep) {
                        if matches!(suffix, b'*' | b'?' | b'-') {
                            p = ep + 1;
                            continue;
                        }
                        break None;
                    }
                    match suffix {
                        b'?' => {
                            if let Some(r) = self.run(s + 1, ep + 1)? {
                                break Some(r);
                            }
                            p = ep + 1;
                        }
                        b'+' => break self.max_expand(s + 1, p, ep)?,
                        b'*' => break self.max_expand(s, p, ep)?,
                        b'-' => break self.min_expand(s, p, ep)?,
                        _ => {
                            s += 1;
                            p = ep;
                        }
                    }
                }
            }
        };
        self.depth += 1;
        Ok(end)
    }

    /// Capture `i` of the match `src[s..e]` (the whole match when the pattern has none).
    fn capture_value(&self, lua: &Lua, i: usize, s: usize, e: usize) -> mlua::Result<Value> {
        if i >= self.level {
            if i != 0 {
                return Err(located(lua, format!("invalid capture index %{}", i + 1)));
            }
            return lua.create_string(&self.src[s..e]).map(Value::String);
        }
        let (init, len) = self.capture[i];
        match len {
            CAP_UNFINISHED => Err(located(lua, "unfinished capture")),
            CAP_POSITION => Ok(Value::Integer(init as i64 + 1)),
            len => lua
                .create_string(&self.src[init..init + len as usize])
                .map(Value::String),
        }
    }

    /// Every capture (`whole`: the match, pushed when the pattern has no capture).
    fn captures(&self, lua: &Lua, whole: Option<(usize, usize)>) -> mlua::Result<Vec<Value>> {
        let n = if self.level == 0 && whole.is_some() {
            1
        } else {
            self.level
        };
        let (s, e) = whole.unwrap_or((0, 0));
        (0..n).map(|i| self.capture_value(lua, i, s, e)).collect()
    }
}

fn pattern(message: &str) -> Fail {
    Fail::Pattern(message.to_string())
}

/// `%a`, `%d`, … (upper case: the complement); any other character stands for itself.
fn class(c: u8, cl: u8) -> bool {
    let res = match cl.to_ascii_lowercase() {
        b'a' => c.is_ascii_alphabetic(),
        b'c' => c.is_ascii_control(),
        b'd' => c.is_ascii_digit(),
        b'g' => c.is_ascii_graphic(),
        b'l' => c.is_ascii_lowercase(),
        b'p' => c.is_ascii_punctuation(),
        b's' => matches!(c, b' ' | 9..=13),
        b'u' => c.is_ascii_uppercase(),
        b'w' => c.is_ascii_alphanumeric(),
        b'x' => c.is_ascii_hexdigit(),
        _ => return cl == c,
    };
    if cl.is_ascii_uppercase() {
        !res
    } else {
        res
    }
}

/// A 1-based, possibly negative string position turned into a 1-based start (`posrelatI`).
fn start_position(pos: i64, len: usize) -> usize {
    if pos > 0 {
        pos as usize
    } else if pos == 0 || pos < -(len as i64) {
        1
    } else {
        (len as i64 + pos + 1) as usize
    }
}

fn truthy(v: &Value) -> bool {
    !matches!(v, Value::Nil | Value::Boolean(false))
}

/// The functions' shared context: the budget and the heap limit.
#[derive(Clone)]
struct Context {
    budget: Arc<Budget>,
    memory: usize,
}

impl Context {
    /// Runs `f` on a fresh matcher and charges its steps; budget and pattern
    /// failures become located Lua errors.
    fn with<'a, T>(
        &self,
        lua: &Lua,
        src: &'a [u8],
        pat: &'a [u8],
        f: impl FnOnce(&mut Matcher<'a>) -> Result<T, MatchError>,
    ) -> mlua::Result<T> {
        let mut m = Matcher::new(src, pat, &self.budget);
        let result = f(&mut m);
        let charged = self.budget.charge(m.used.saturating_add(HOST_CALL));
        match result {
            Ok(v) => charged.map(|()| v).map_err(|msg| located(lua, msg)),
            Err(MatchError::Fail(Fail::Pattern(msg))) => Err(located(lua, msg)),
            Err(MatchError::Fail(Fail::Budget)) => {
                let msg = match charged {
                    Err(msg) => msg,
                    Ok(()) => self.budget.trip_instructions(),
                };
                Err(located(lua, msg))
            }
            Err(MatchError::Lua(e)) => Err(e),
        }
    }

    fn memory_error(&self, lua: &Lua) -> mlua::Error {
        located(
            lua,
            format!("memory limit of {} MiB exceeded", self.memory >> 20),
        )
    }
}

/// A matcher failure or an error of Lua code the matcher called (`gsub`'s function).
enum MatchError {
    Fail(Fail),
    Lua(mlua::Error),
}

impl From<Fail> for MatchError {
    fn from(f: Fail) -> Self {
        MatchError::Fail(f)
    }
}

impl From<mlua::Error> for MatchError {
    fn from(e: mlua::Error) -> Self {
        MatchError::Lua(e)
    }
}

fn no_specials(p: &[u8]) -> bool {
    !p.iter().any(|c| SPECIALS.contains(c))
}

/// `string.find` (`find`) and `string.match`.
fn find_or_match(
    lua: &Lua,
    cx: &Context,
    (s, p, init, plain): (LuaString, LuaString, Option<i64>, Value),
    find: bool,
) -> mlua::Result<MultiValue> {
    let (s, p) = (s.as_bytes(), p.as_bytes());
    let (s, p): (&[u8], &[u8]) = (&s, &p);
    let init = start_position(init.unwrap_or(1), s.len()) - 1;
    if init > s.len() {
        return Ok(MultiValue::from_vec(vec![Value::Nil]));
    }
    if find && (truthy(&plain) || no_specials(p)) {
        cx.budget
            .charge(((s.len() - init) / SCAN_BYTES_PER_STEP) as i64 + 1)
            .map_err(|m| located(lua, m))?;
        let found = memchr::memmem::find(&s[init..], p).map(|i| {
            let start = init + i;
            vec![
                Value::Integer(start as i64 + 1),
                Value::Integer((start + p.len()) as i64),
            ]
        });
        return Ok(MultiValue::from_vec(found.unwrap_or(vec![Value::Nil])));
    }
    let anchor = p.first() == Some(&b'^');
    let pat = if anchor { &p[1..] } else { p };
    let found = cx.with(lua, s, pat, |m| {
        let mut s1 = init;
        loop {
            m.reset();
            if let Some(e) = m.run(s1, 0)? {
                return Ok(Some((s1, e, m.captures(lua, (!find).then_some((s1, e)))?)));
            }
            if anchor || s1 >= m.src.len() {
                return Ok(None);
            }
            s1 += 1;
        }
    })?;
    Ok(MultiValue::from_vec(match found {
        None => vec![Value::Nil],
        Some((s1, e, captures)) if find => {
            let mut out = vec![Value::Integer(s1 as i64 + 1), Value::Integer(e as i64)];
            out.extend(captures);
            out
        }
        Some((_, _, captures)) => captures,
    }))
}

/// `string.gmatch(s, pattern [, init])`: an iterator over the matches.
fn gmatch(
    lua: &Lua,
    cx: &Context,
    (s, p, init): (LuaString, LuaString, Option<i64>),
) -> mlua::Result<mlua::Function> {
    let src = s.as_bytes().to_vec();
    let pat = p.as_bytes().to_vec();
    let mut next = (start_position(init.unwrap_or(1), src.len()) - 1).min(src.len() + 1);
    let mut last: Option<usize> = None;
    let cx = cx.clone();
    lua.create_function_mut(move |lua, ()| {
        let found = cx.with(lua, &src, &pat, |m| {
            let mut at = next;
            while at <= m.src.len() {
                m.reset();
                match m.run(at, 0)? {
                    Some(e) if Some(e) != last => {
                        return Ok(Some((e, m.captures(lua, Some((at, e)))?)));
                    }
                    _ => at += 1,
                }
            }
            Ok(None)
        })?;
        Ok(MultiValue::from_vec(match found {
            Some((e, captures)) => {
                next = e;
                last = Some(e);
                captures
            }
            None => {
                next = src.len() + 1;
                Vec::new()
            }
        }))
    })
}

/// Appends the replacement of the match `src[s..e]`; false when the original text was kept.
fn replace(
    lua: &Lua,
    m: &mut Matcher,
    out: &mut Vec<u8>,
    (s, e): (usize, usize),
    repl: &Value,
) -> Result<bool, MatchError> {
    let value = match repl {
        Value::String(r) => {
            let r = r.as_bytes();
            let mut i = 0;
            while let Some(k) = memchr::memchr(b'%', &r[i..]) {
                out.extend_from_slice(&r[i..i + k]);
                let q = i + k + 1;
                match r.get(q) {
                    Some(b'%') => out.push(b'%'),
                    Some(b'0') => out.extend_from_slice(&m.src[s..e]),
                    Some(d) if d.is_ascii_digit() => {
                        match m.capture_value(lua, (d - b'1') as usize, s, e)? {
                            Value::Integer(n) => out.extend_from_slice(n.to_string().as_bytes()),
                            Value::String(c) => out.extend_from_slice(&c.as_bytes()),
                            _ => {}
                        }
                    }
                    _ => {
                        return Err(MatchError::Lua(located(
                            lua,
                            "invalid use of '%' in replacement string",
                        )))
                    }
                }
                i = q + 1;
            }
            out.extend_from_slice(&r[i..]);
            m.tick((r.len() / BYTES_PER_STEP) as i64)?;
            return Ok(true);
        }
        Value::Function(f) => {
            f.call::<Value>(MultiValue::from_vec(m.captures(lua, Some((s, e)))?))?
        }
        Value::Table(t) => t.get::<Value>(m.capture_value(lua, 0, s, e)?)?,
        _ => Value::Nil,
    };
    if !truthy(&value) {
        out.extend_from_slice(&m.src[s..e]);
        return Ok(false);
    }
    let type_name = value.type_name();
    match value {
        Value::String(_) | Value::Integer(_) | Value::Number(_) => {
            if let Some(text) = lua.coerce_string(value)? {
                out.extend_from_slice(&text.as_bytes());
                m.tick((text.as_bytes().len() / BYTES_PER_STEP) as i64)?;
            }
            Ok(true)
        }
        _ => Err(MatchError::Lua(located(
            lua,
            format!("invalid replacement value (a {type_name})"),
        ))),
    }
}

/// `string.gsub(s, pattern, repl [, n])`.
fn gsub(
    lua: &Lua,
    cx: &Context,
    (s, p, repl, max): (LuaString, LuaString, Value, Option<i64>),
) -> mlua::Result<(Value, i64)> {
    let repl = match repl {
        Value::Integer(_) | Value::Number(_) => match lua.coerce_string(repl)? {
            Some(text) => Value::String(text),
            None => Value::Nil,
        },
        r @ (Value::String(_) | Value::Function(_) | Value::Table(_)) => r,
        other => {
            return Err(located(
                lua,
                format!(
                    "bad argument #3 to 'gsub' (string/function/table expected, got {})",
                    other.type_name()
                ),
            ))
        }
    };
    let original = s.clone();
    let (src, p) = (s.as_bytes(), p.as_bytes());
    let (src, p): (&[u8], &[u8]) = (&src, &p);
    let max = max.unwrap_or(src.len() as i64 + 1);
    let anchor = p.first() == Some(&b'^');
    let pat = if anchor { &p[1..] } else { p };
    let memory = cx.memory;
    let (out, n, changed) = cx.with(lua, src, pat, |m| {
        let mut out = Vec::new();
        let (mut n, mut changed, mut at, mut last) = (0i64, false, 0usize, None);
        while n < max {
            m.reset();
            match m.run(at, 0)? {
                Some(e) if Some(e) != last => {
                    n += 1;
                    changed |= replace(lua, m, &mut out, (at, e), &repl)?;
                    at = e;
                    last = Some(e);
                }
                _ if at < src.len() => {
                    out.push(src[at]);
                    at += 1;
                }
                _ => break,
            }
            if out.len() > memory {
                return Err(MatchError::Lua(cx.memory_error(lua)));
            }
            if anchor {
                break;
            }
        }
        out.extend_from_slice(&src[at..]);
        Ok((out, n, changed))
    })?;
    if !changed {
        return Ok((Value::String(original), n));
    }
    if out.len() > memory {
        return Err(cx.memory_error(lua));
    }
    Ok((Value::String(lua.create_string(out)?), n))
}

/// Replaces the pattern functions of the `string` table (which is also the
/// strings' `__index`, so `s:find(...)` uses them too).
pub(crate) fn register(lua: &Lua, budget: Arc<Budget>, memory: usize) -> mlua::Result<()> {
    let string: Table = lua.globals().raw_get("string")?;
    let cx = Context { budget, memory };
    let c = cx.clone();
    string.raw_set(
        "find",
        lua.create_function(move |lua, args| find_or_match(lua, &c, args, true))?,
    )?;
    let c = cx.clone();
    string.raw_set(
        "match",
        lua.create_function(move |lua, (s, p, init)| {
            find_or_match(lua, &c, (s, p, init, Value::Nil), false)
        })?,
    )?;
    let c = cx.clone();
    string.raw_set(
        "gmatch",
        lua.create_function(move |lua, args| gmatch(lua, &c, args))?,
    )?;
    string.raw_set(
        "gsub",
        lua.create_function(move |lua, args| gsub(lua, &cx, args))?,
    )?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    /// Runs `cases` (a Lua list of {subject, pattern, replacement}) through
    /// find, match, gmatch and gsub and returns one line per result.
    const DRIVER: &str = r#"
        local cases = ...
        local out = {}
        local function show(ok, ...)
          if not ok then return "error" end
          local t = table.pack(...)
          for i = 1, t.n do t[i] = tostring(t[i]) end
          return table.concat(t, ",", 1, t.n)
        end
        for _, c in ipairs(cases) do
          local s, p, r = c[1], c[2], c[3]
          out[#out + 1] = show(pcall(string.find, s, p))
          out[#out + 1] = show(pcall(string.find, s, p, 2))
          out[#out + 1] = show(pcall(string.find, s, p, -3, true))
          out[#out + 1] = show(pcall(string.match, s, p))
          out[#out + 1] = show(pcall(string.gsub, s, p, r))
          out[#out + 1] = show(pcall(string.gsub, s, p, r, 1))
          out[#out + 1] = show(pcall(string.gsub, s, p, function(a) return a and "<" .. tostring(a) .. ">" end))
          out[#out + 1] = show(pcall(function()
            local seen = {}
            for a, b in string.gmatch(s, p) do seen[#seen + 1] = tostring(a) .. "/" .. tostring(b) end
            return table.concat(seen, " ")
          end))
        end
        return table.concat(out, "\n")
    "#;

    fn run(lua: &Lua, cases: &[(String, String, String)]) -> String {
        let list = lua
            .create_sequence_from(cases.iter().map(|(s, p, r)| {
                lua.create_sequence_from([s.as_str(), p.as_str(), r.as_str()])
                    .unwrap()
            }))
            .unwrap();
        lua.load(DRIVER).call::<String>(list).unwrap()
    }

    fn budgeted() -> Lua {
        let lua = Lua::new();
        let budget = Arc::new(Budget::default());
        budget.start(i64::MAX / 4, Duration::from_secs(3600));
        register(&lua, budget, 1 << 30).unwrap();
        lua
    }

    /// Deterministic xorshift, so the generated patterns repeat.
    fn next(state: &mut u64) -> u64 {
        *state ^= *state << 13;
        *state ^= *state >> 7;
        *state ^= *state << 17;
        *state
    }

    #[test]
    fn the_budgeted_matcher_agrees_with_lua_on_every_result() {
        let mut cases: Vec<(String, String, String)> = [
            ("hello world", "o w", "%0%0"),
            ("hello world", "(o)(r)", "%2%1"),
            ("hello world", "^h(.-)o", "[%1]"),
            ("key = value", "(%w+)%s*=%s*(%w+)", "%2=%1"),
            ("THE (quick) fox", "%((%a+)%)", "%1"),
            ("f(a(b)c)d", "%b()", "X"),
            ("THE (quick) fox", "%f[%a]%a+", "w"),
            ("aaa", "a-b", "-"),
            ("aaa", "^a*$", "x"),
            ("abc", "()b()", "%1"),
            ("abcabc", "(abc)%1", "!"),
            ("a.b.c", "%.", "%%"),
            ("x = 1, y = 22", "%d+", "<%0>"),
            ("[]]", "[]]", "r"),
            ("a-z", "[a%-z]+", "q"),
            ("hello", "", "-"),
            ("hello", "l*", "L"),
            ("tab\there", "%s", "_"),
            ("Ünïcode bytes", "[\u{80}-\u{ff}]+", "?"),
            ("abc", "[^%a]", "0"),
            ("abc", "%", "bad"),
            ("abc", "[a", "bad"),
            ("abc", "(a", "bad"),
            ("abc", "a)", "bad"),
            ("abc", "%1", "bad"),
            ("abc", "%b", "bad"),
            ("abc", "%fx", "bad"),
            ("abc", "b", "%2"),
            ("abc", "b", "%x"),
            ("12 abc 3.5", "%x+", "%0"),
            ("$^", "%$%^", "e"),
            ("end$", "d$", "D"),
        ]
        .iter()
        .map(|(s, p, r)| (s.to_string(), p.to_string(), r.to_string()))
        .collect();
        // Random patterns over a small alphabet of pattern items.
        let items = [
            "a", "b", ".", "%a", "%d", "[ab]", "[^a]", "*", "+", "-", "?", "(", ")", "()", "%1",
            "^", "$", "%b()", "%f[%w]", "%", "[", "]",
        ];
        let subjects = ["", "a", "ab", "aab(b)a1", "ba(a)b 12 b", "((a)b)"];
        let mut seed = 0x9E37_79B9_7F4A_7C15u64;
        for _ in 0..400 {
            let n = 1 + next(&mut seed) % 5;
            let p: String = (0..n)
                .map(|_| items[(next(&mut seed) % items.len() as u64) as usize])
                .collect();
            let s = subjects[(next(&mut seed) % subjects.len() as u64) as usize];
            cases.push((s.to_string(), p, "<%0>".to_string()));
        }
        let reference = run(&Lua::new(), &cases);
        let ours = run(&budgeted(), &cases);
        for (i, (a, b)) in reference.lines().zip(ours.lines()).enumerate() {
            assert_eq!(a, b, "case {:?}", cases[i / 8]);
        }
        assert_eq!(reference.lines().count(), ours.lines().count());
        assert_eq!(reference.lines().count(), cases.len() * 8);
    }

    #[test]
    fn a_backtracking_pattern_stops_at_the_budget() {
        let lua = Lua::new();
        let budget = Arc::new(Budget::default());
        budget.start(1_000_000, Duration::from_secs(3600));
        register(&lua, Arc::clone(&budget), 1 << 30).unwrap();
        let e = lua
            .load(r#"return string.find(string.rep("a", 40), string.rep("a*", 40) .. "b")"#)
            .exec()
            .unwrap_err()
            .to_string();
        assert!(e.contains("instruction budget of 1000000 exceeded"), "{e}");
        assert!(budget.exhausted());
    }
}
