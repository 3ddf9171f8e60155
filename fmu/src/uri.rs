//! The resource-location URI of `fmi2Instantiate` turned into a directory path.
//!
//! Importers pass the FMU's `resources/` directory as a `file` URI (RFC 8089).
//! Accepted forms: `file:///abs/path`, `file:/abs/path` and
//! `file://localhost/abs/path`; `%XX` escapes are decoded (fmpy, for example,
//! writes a space as `%20`). Other schemes and other hosts are errors.
//!
//! ## Reference
//! FMI 2.0 standard, section 2.1.5 (`fmuResourceLocation` is a URI, RFC 3986);
//! RFC 8089 (the `file` URI scheme, its `file:/path` and `file://localhost/path` forms).

use std::path::PathBuf;

use crate::error::FmuError;

/// The local directory a resource URI names.
pub fn resource_dir(uri: &str) -> Result<PathBuf, FmuError> {
    let bad = |message: String| FmuError::ResourceLocation {
        uri: uri.into(),
        message,
    };
    let path = if let Some(rest) = uri.strip_prefix("file://localhost/") {
        format!("/{rest}")
    } else if let Some(rest) = uri.strip_prefix("file:///") {
        format!("/{rest}")
    } else if let Some(rest) = uri.strip_prefix("file://") {
        let host = rest.split('/').next().unwrap_or_default();
        return Err(bad(format!(
            "names host \"{host}\"; only local files (file:///, file:/, file://localhost/) are supported"
        )));
    } else if let Some(rest) = uri.strip_prefix("file:/") {
        format!("/{rest}")
    } else {
        return Err(bad(
            "is not a file URI (file:///, file:/ or file://localhost/)".into(),
        ));
    };
    let decoded = percent_decode(&path).map_err(bad)?;
    Ok(PathBuf::from(decoded))
}

/// Decodes `%XX` escapes; the result must be UTF-8.
fn percent_decode(s: &str) -> Result<String, String> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = bytes
                .get(i + 1..i + 3)
                .and_then(|h| std::str::from_utf8(h).ok())
                .and_then(|h| u8::from_str_radix(h, 16).ok())
                .ok_or_else(|| format!("bad percent escape at byte {i}"))?;
            out.push(hex);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| "percent escapes do not decode to UTF-8".to_owned())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_three_local_forms_name_the_same_directory() {
        for uri in [
            "file:///tmp/fmu/resources",
            "file:/tmp/fmu/resources",
            "file://localhost/tmp/fmu/resources",
        ] {
            assert_eq!(
                resource_dir(uri).unwrap(),
                PathBuf::from("/tmp/fmu/resources"),
                "{uri}"
            );
        }
    }

    #[test]
    fn percent_escapes_are_decoded() {
        assert_eq!(
            resource_dir("file:///tmp/my%20fmu/r%C3%A9sources/").unwrap(),
            PathBuf::from("/tmp/my fmu/résources/")
        );
    }

    #[test]
    fn other_schemes_hosts_and_bad_escapes_are_errors() {
        assert!(resource_dir("http://example.org/r")
            .unwrap_err()
            .to_string()
            .contains("not a file URI"));
        assert!(resource_dir("file://server/share")
            .unwrap_err()
            .to_string()
            .contains("server"));
        assert!(resource_dir("file:///tmp/%G1")
            .unwrap_err()
            .to_string()
            .contains("percent"));
        assert!(resource_dir("file:///tmp/%2")
            .unwrap_err()
            .to_string()
            .contains("percent"));
        assert!(resource_dir("file:///tmp/%FF").is_err());
        assert!(resource_dir("/tmp/resources").is_err());
    }
}
