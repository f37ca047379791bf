//! Logging, for both standards: categories, debug switches, and one fixed buffer per instance.
//!
//! Messages are formatted into a fixed buffer inside the instance (no heap allocation, so the
//! step path may log) and handed, NUL-terminated, to the instance's sink: the importer's C
//! callback (set up by the fmi2 or fmi3 crate's ffi module) or a Rust closure.
//!
//! Debug categories follow `loggingOn` and SetDebugLogging. Messages of status Error and Fatal
//! are not debug logging: they are always passed on, so that every error has its reason on
//! record.

use std::ffi::{CStr, CString};
use std::fmt::{self, Write};

/// A log category: an index into the instance's category list (the five standard ones first,
/// then the model's extras from `ModelInfo::extra_log_categories`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Category(pub u8);

impl Category {
    pub const EVENTS: Category = Category(0);
    pub const WARNING: Category = Category(1);
    pub const ERROR: Category = Category(2);
    pub const FATAL: Category = Category(3);
    pub const ALL: Category = Category(4);
    /// The model's n-th extra category.
    pub const fn model(n: u8) -> Category {
        Category(5 + n)
    }
}

pub const STANDARD_CATEGORIES: [(&str, &str); 5] = [
    ("logEvents", "Events: initialization, mode switches, terminations"),
    ("logStatusWarning", "Calls that returned fmi2Warning"),
    ("logStatusError", "Calls that returned fmi2Error (always logged)"),
    ("logStatusFatal", "Calls that returned fmi2Fatal (always logged)"),
    ("logAll", "Every message of every category"),
];

/// Severity of a message (the status passed to the logger).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Level {
    Ok,
    Warning,
    Error,
    Fatal,
}

const BUF: usize = 1024;

struct FixedBuf {
    bytes: [u8; BUF],
    len: usize,
}

impl Write for FixedBuf {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        // Keep one byte for the terminating NUL; truncate silently at a char boundary.
        for ch in s.chars() {
            let mut tmp = [0u8; 4];
            let enc = ch.encode_utf8(&mut tmp).as_bytes();
            let enc: &[u8] = if ch == '\0' { b"?" } else { enc };
            if self.len + enc.len() >= BUF {
                return Ok(());
            }
            self.bytes[self.len..self.len + enc.len()].copy_from_slice(enc);
            self.len += enc.len();
        }
        Ok(())
    }
}

/// One message as the importer's logger receives it.
#[derive(Clone, Copy, Debug)]
pub struct LogMessage<'a> {
    pub instance_name: &'a str,
    pub level: Level,
    pub category: &'a str,
    pub message: &'a str,
}

/// One message as NUL-terminated strings, for a C callback (valid during the call only).
#[derive(Clone, Copy, Debug)]
pub struct CMessage<'a> {
    pub instance_name: &'a CStr,
    pub level: Level,
    pub category: &'a CStr,
    pub message: &'a CStr,
}

/// Where messages go: the importer's C callback (wrapped by a standard's ffi module), a Rust
/// closure, or nowhere.
pub enum Sink {
    C(Box<dyn FnMut(&CMessage) + Send>),
    Rust(Box<dyn FnMut(&LogMessage) + Send>),
    None,
}

/// The logging state of one instance.
pub struct Logger {
    sink: Sink,
    instance_name: CString,
    category_names: Vec<CString>,
    enabled: Vec<bool>,
    buf: FixedBuf,
    /// The function being called (set by the guard), for the model's messages.
    pub(crate) call: &'static str,
    /// When set, every message is also recorded here (for tests of the runtime).
    pub capture: Option<Vec<String>>,
    /// A message of status Warning was logged (passed on or not) since [`Logger::take_warned`].
    warned: bool,
}

impl Logger {
    /// A logger passing messages to `sink`.
    pub fn new(sink: Sink, instance_name: CString, extra: &[(&str, &str)], logging_on: bool) -> Self {
        Self::with_sink(sink, instance_name, extra, logging_on)
    }

    /// A logger that passes every message to `f` (the safe API's fmi2CallbackLogger).
    pub fn with_closure(
        instance_name: &str,
        extra: &[(&str, &str)],
        logging_on: bool,
        f: impl FnMut(&LogMessage) + Send + 'static,
    ) -> Self {
        let name = CString::new(instance_name.replace('\0', "?")).unwrap_or_default();
        Self::with_sink(Sink::Rust(Box::new(f)), name, extra, logging_on)
    }

    fn with_sink(sink: Sink, instance_name: CString, extra: &[(&str, &str)], logging_on: bool) -> Self {
        let category_names: Vec<CString> =
            STANDARD_CATEGORIES.iter().chain(extra.iter()).map(|(n, _)| CString::new(*n).unwrap_or_default()).collect();
        let n = category_names.len();
        Logger {
            sink,
            instance_name,
            category_names,
            enabled: vec![logging_on; n],
            buf: FixedBuf { bytes: [0; BUF], len: 0 },
            call: "",
            capture: None,
            warned: false,
        }
    }

    /// A logger with no importer behind it (for driving a model from Rust): messages are only
    /// recorded in `capture`.
    pub fn silent(extra: &[(&str, &str)]) -> Self {
        let mut l = Logger::new(Sink::None, CString::new("rust").unwrap_or_default(), extra, true);
        l.capture = Some(Vec::new());
        l
    }

    pub fn instance_name(&self) -> &str {
        self.instance_name.to_str().unwrap_or("?")
    }

    /// SetDebugLogging: `names` empty means every category.
    pub fn set_debug_logging(&mut self, on: bool, names: &[&str]) -> Result<(), String> {
        if names.is_empty() {
            self.enabled.iter_mut().for_each(|e| *e = on);
            return Ok(());
        }
        let mut idx = Vec::with_capacity(names.len());
        for n in names {
            match self.category_names.iter().position(|c| c.to_bytes() == n.as_bytes()) {
                Some(i) => idx.push(i),
                None => {
                    let known: Vec<&str> = self.category_names.iter().map(|c| c.to_str().unwrap_or("")).collect();
                    return Err(format!("unknown log category \"{n}\" (known: {})", known.join(", ")));
                }
            }
        }
        for i in idx {
            self.enabled[i] = on;
        }
        Ok(())
    }

    /// Whether a message of this category and level would be passed on.
    pub fn enabled(&self, cat: Category, level: Level) -> bool {
        matches!(level, Level::Error | Level::Fatal)
            || self.enabled.get(cat.0 as usize).copied().unwrap_or(false)
            || self.enabled.get(Category::ALL.0 as usize).copied().unwrap_or(false)
    }

    /// Whether a message of status Warning was logged since the last call, and clears it: a call
    /// that logged one returns Warning, not OK (FMI 2.0 section 2.1.3, FMI 3.0 section 2.2.3:
    /// Warning is the status of a call that had the logger report a problem), whether or not
    /// the message's category was passed on.
    pub fn take_warned(&mut self) -> bool {
        std::mem::take(&mut self.warned)
    }

    /// `s`, the status of a call begun after [`Logger::take_warned`], as returned: `ok` becomes
    /// `warning` if the call logged a warning.
    pub fn status_of_call<S: PartialEq>(&mut self, s: S, ok: S, warning: S) -> S {
        if self.take_warned() && s == ok {
            warning
        } else {
            s
        }
    }

    pub fn log(&mut self, level: Level, cat: Category, args: fmt::Arguments) {
        self.warned |= level == Level::Warning;
        if !self.enabled(cat, level) {
            return;
        }
        self.buf.len = 0;
        let _ = self.buf.write_fmt(args);
        let len = self.buf.len;
        self.buf.bytes[len] = 0;
        if let Some(c) = self.capture.as_mut() {
            c.push(String::from_utf8_lossy(&self.buf.bytes[..len]).into_owned());
        }
        let cat_name: &CStr = self.category_names.get(cat.0 as usize).map(|c| c.as_c_str()).unwrap_or(c"logAll");
        match &mut self.sink {
            Sink::C(f) => f(&CMessage {
                instance_name: &self.instance_name,
                level,
                category: cat_name,
                message: CStr::from_bytes_until_nul(&self.buf.bytes[..=len]).unwrap_or(c""),
            }),
            Sink::Rust(f) => f(&LogMessage {
                instance_name: self.instance_name.to_str().unwrap_or("?"),
                level,
                category: cat_name.to_str().unwrap_or("?"),
                // The buffer only ever receives whole UTF-8 characters.
                message: std::str::from_utf8(&self.buf.bytes[..len]).unwrap_or("?"),
            }),
            Sink::None => {}
        }
    }
}

/// The handle a model gets to log from `initialize` and `do_step`.
pub struct Log<'a> {
    pub(crate) logger: &'a mut Logger,
}

impl<'a> Log<'a> {
    pub fn new(logger: &'a mut Logger) -> Self {
        Log { logger }
    }
    pub fn enabled(&self, cat: Category) -> bool {
        self.logger.enabled(cat, Level::Ok)
    }
    /// The FMI function being called ("fmi2DoStep", "fmi3DoStep", ...), to begin a message with.
    pub fn call(&self) -> &'static str {
        self.logger.call
    }
    /// An informational message in `cat`.
    pub fn info(&mut self, cat: Category, args: fmt::Arguments) {
        self.logger.log(Level::Ok, cat, args);
    }
    pub fn warning(&mut self, args: fmt::Arguments) {
        self.logger.log(Level::Warning, Category::WARNING, args);
    }
}
