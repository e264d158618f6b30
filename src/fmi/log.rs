//! Logging through the host's `fmi2CallbackLogger`, per declared category.

use std::ffi::CString;

use fmi_sys::fmi2;

use super::meta::LOG_CATEGORIES;

/// FMI status codes as plain integers (the `fmi2Status` enum of the standard).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
}

impl Status {
    pub fn to_fmi(self) -> fmi2::fmi2Status {
        match self {
            Status::Ok => fmi2::fmi2Status_fmi2OK,
            Status::Warning => fmi2::fmi2Status_fmi2Warning,
            Status::Discard => fmi2::fmi2Status_fmi2Discard,
            Status::Error => fmi2::fmi2Status_fmi2Error,
            Status::Fatal => fmi2::fmi2Status_fmi2Fatal,
        }
    }
}

/// Index of a category in [`LOG_CATEGORIES`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    Error = 0,
    Warning = 1,
    Events = 2,
    Calls = 3,
}

/// The host's logger, copied at `fmi2Instantiate` (the struct the host passed may not
/// outlive that call), plus the per-category switches of `fmi2SetDebugLogging`.
pub struct Logger {
    callback: fmi2::fmi2CallbackLogger,
    environment: fmi2::fmi2ComponentEnvironment,
    instance_name: CString,
    enabled: [bool; LOG_CATEGORIES.len()],
}

impl Logger {
    /// `logging_on` is `fmi2Instantiate`'s flag: it switches on every category. Without it
    /// errors and warnings are still reported (they are not debug output); events and
    /// calls stay silent until `fmi2SetDebugLogging` asks for them.
    pub fn new(
        callback: fmi2::fmi2CallbackLogger,
        environment: fmi2::fmi2ComponentEnvironment,
        instance_name: &str,
        logging_on: bool,
    ) -> Self {
        let mut enabled = [logging_on; LOG_CATEGORIES.len()];
        enabled[Category::Error as usize] = true;
        enabled[Category::Warning as usize] = true;
        Logger { callback, environment, instance_name: CString::new(instance_name.replace('\0', " ")).unwrap_or_default(), enabled }
    }

    /// `fmi2SetDebugLogging` as FMI 2.0 defines it: `on` with no categories logs every
    /// category; `on` with categories logs only the listed ones; off with no categories
    /// silences the debug categories (events, calls); off with categories silences the
    /// listed ones.
    /// Errors are never silenced: a rejected call always says why.
    pub fn set(&mut self, on: bool, categories: &[String]) -> Result<(), String> {
        let mut listed = [false; LOG_CATEGORIES.len()];
        for c in categories {
            let i = LOG_CATEGORIES.iter().position(|k| k.name == c).ok_or_else(|| {
                let known: Vec<&str> = LOG_CATEGORIES.iter().map(|k| k.name).collect();
                format!("unknown log category \"{c}\" (declared: {})", known.join(", "))
            })?;
            listed[i] = true;
        }
        for (i, enabled) in self.enabled.iter_mut().enumerate() {
            *enabled = match (on, categories.is_empty()) {
                (true, true) => true,
                (true, false) => listed[i],
                // as at fmi2Instantiate with loggingOn = false: errors and warnings only
                (false, true) => i <= Category::Warning as usize,
                (false, false) => *enabled && !listed[i],
            };
        }
        self.enabled[Category::Error as usize] = true;
        Ok(())
    }

    pub fn enabled(&self, category: Category) -> bool {
        self.enabled[category as usize]
    }

    /// Sends one message, passed as the argument of a `"%s"` format so that `%` in
    /// the text is never interpreted.
    pub fn log(&self, status: Status, category: Category, message: &str) {
        if !self.enabled(category) {
            return;
        }
        let Some(callback) = self.callback else { return };
        let text = CString::new(message.replace('\0', " ")).unwrap_or_default();
        let cat = CString::new(LOG_CATEGORIES[category as usize].name).unwrap_or_default();
        // SAFETY: `callback` is the host's logger copied at instantiation; every string
        // argument is a valid NUL-terminated C string that lives across the call, and
        // the format "%s" consumes exactly the one variadic argument passed.
        unsafe {
            callback(self.environment, self.instance_name.as_ptr(), status.to_fmi(), cat.as_ptr(), c"%s".as_ptr(), text.as_ptr());
        }
    }
}
