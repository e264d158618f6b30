//! `fmuResourceLocation` is a URI (RFC 3986), not a path.

use std::path::PathBuf;

/// Decodes a `file:` URI into a path: accepts `file:///p`, `file://localhost/p` and
/// `file:/p`, and percent-escapes (`%20`, UTF-8 sequences such as `%C3%A9`).
pub fn file_uri_to_path(uri: &str) -> Result<PathBuf, String> {
    let rest = uri.strip_prefix("file:").ok_or_else(|| format!("resource location \"{uri}\" is not a file: URI"))?;
    let path = if let Some(authority_and_path) = rest.strip_prefix("//") {
        let (authority, path) = authority_and_path.split_at(authority_and_path.find('/').unwrap_or(authority_and_path.len()));
        if !(authority.is_empty() || authority.eq_ignore_ascii_case("localhost")) {
            return Err(format!("resource location \"{uri}\" names a remote host \"{authority}\""));
        }
        path
    } else {
        rest
    };
    if !path.starts_with('/') {
        return Err(format!("resource location \"{uri}\" has no absolute path"));
    }
    let decoded = percent_decode(path).ok_or_else(|| format!("resource location \"{uri}\" has a bad percent-escape"))?;
    let text = String::from_utf8(decoded).map_err(|_| format!("resource location \"{uri}\" is not UTF-8 after decoding"))?;
    Ok(PathBuf::from(text))
}

fn percent_decode(s: &str) -> Option<Vec<u8>> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = s.get(i + 1..i + 3)?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decodes_the_forms_hosts_send() {
        assert_eq!(file_uri_to_path("file:///tmp/a%20b/resources").unwrap(), PathBuf::from("/tmp/a b/resources"));
        assert_eq!(file_uri_to_path("file:/tmp/x").unwrap(), PathBuf::from("/tmp/x"));
        assert_eq!(file_uri_to_path("file://localhost/tmp/x").unwrap(), PathBuf::from("/tmp/x"));
        assert_eq!(file_uri_to_path("file:///tmp/caf%C3%A9/").unwrap(), PathBuf::from("/tmp/café/"));
        assert!(file_uri_to_path("http://x/y").is_err());
        assert!(file_uri_to_path("file://server/share").is_err());
        assert!(file_uri_to_path("file:///bad%2").is_err());
        assert!(file_uri_to_path("file:///bad%zz").is_err());
        assert!(file_uri_to_path("file:///bad%FF").is_err());
    }
}
