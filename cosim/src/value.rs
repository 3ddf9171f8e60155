//! A scalar value of one of the FMI 2.0 base types.

use mlua::{Lua, Value as LuaValue};

/// The FMI 2.0 base type of a variable (an Enumeration is set and read as an Integer).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// fmi2Real.
    Real,
    /// fmi2Integer.
    Integer,
    /// fmi2Boolean.
    Boolean,
    /// fmi2String.
    String,
    /// An Enumeration (an fmi2Integer on the interface).
    Enumeration,
}

impl Kind {
    /// The name in modelDescription.xml.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Real => "Real",
            Kind::Integer => "Integer",
            Kind::Boolean => "Boolean",
            Kind::String => "String",
            Kind::Enumeration => "Enumeration",
        }
    }

    /// The type on the FMI interface (an Enumeration travels as an Integer).
    pub fn wire(self) -> Kind {
        match self {
            Kind::Enumeration => Kind::Integer,
            k => k,
        }
    }
}

/// One value.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// A Real.
    Real(f64),
    /// An Integer (or Enumeration).
    Integer(i32),
    /// A Boolean.
    Boolean(bool),
    /// A String.
    String(String),
}

impl Value {
    /// The value of a Lua number, boolean or string.
    pub fn from_lua(v: &LuaValue) -> Result<Value, String> {
        match v {
            LuaValue::Integer(i) => i32::try_from(*i)
                .map(Value::Integer)
                .or(Ok(Value::Real(*i as f64))),
            LuaValue::Number(x) => Ok(Value::Real(*x)),
            LuaValue::Boolean(b) => Ok(Value::Boolean(*b)),
            LuaValue::String(s) => Ok(Value::String(s.to_string_lossy())),
            other => Err(format!(
                "must be a number, boolean or string, not a {}",
                other.type_name()
            )),
        }
    }

    /// The value in Lua.
    pub fn to_lua(&self, lua: &Lua) -> mlua::Result<LuaValue> {
        Ok(match self {
            Value::Real(x) => LuaValue::Number(*x),
            Value::Integer(i) => LuaValue::Integer(*i as i64),
            Value::Boolean(b) => LuaValue::Boolean(*b),
            Value::String(s) => LuaValue::String(lua.create_string(s)?),
        })
    }

    /// This value as a variable of `kind`, if it fits: an integral number
    /// for an Integer, any number for a Real.
    pub fn coerce(&self, kind: Kind) -> Option<Value> {
        match (self, kind.wire()) {
            (Value::Real(x), Kind::Real) => Some(Value::Real(*x)),
            (Value::Integer(i), Kind::Real) => Some(Value::Real(*i as f64)),
            (Value::Integer(i), Kind::Integer) => Some(Value::Integer(*i)),
            (Value::Real(x), Kind::Integer)
                if x.fract() == 0.0 && *x >= i32::MIN as f64 && *x <= i32::MAX as f64 =>
            {
                Some(Value::Integer(*x as i32))
            }
            (Value::Boolean(b), Kind::Boolean) => Some(Value::Boolean(*b)),
            (Value::String(s), Kind::String) => Some(Value::String(s.clone())),
            _ => None,
        }
    }

    /// The value as a number for plots (booleans 0/1, strings NaN).
    pub fn as_f64(&self) -> f64 {
        match self {
            Value::Real(x) => *x,
            Value::Integer(i) => *i as f64,
            Value::Boolean(b) => f64::from(u8::from(*b)),
            Value::String(_) => f64::NAN,
        }
    }
}

impl std::fmt::Display for Value {
    /// Reals in the shortest form that reads back bit for bit.
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self {
            Value::Real(x) => write!(f, "{x:?}"),
            Value::Integer(i) => write!(f, "{i}"),
            Value::Boolean(b) => write!(f, "{}", u8::from(*b)),
            Value::String(s) => write!(f, "\"{}\"", s.replace('"', "\"\"")),
        }
    }
}
