//! The C-boundary plumbing both standards share, and the only module of the core with unsafe
//! code: an instance behind an opaque pointer (fmi2Component, fmi3Instance) with a tag that
//! recognises the runtime's own instances, and the conversion of C strings and (pointer,
//! length) pairs. Each standard's ffi module calls these with its C types; no panic unwinds out
//! of them.

use std::ffi::{c_char, c_void, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// What the opaque pointer points to: a tag (one per standard), then the instance.
#[repr(C)]
struct Component<T> {
    tag: u64,
    inst: T,
}

/// The opaque pointer of a new instance tagged `tag`; free it with [`free`] and the same tag.
pub fn into_handle<T>(inst: T, tag: u64) -> *mut c_void {
    Box::into_raw(Box::new(Component { tag, inst })) as *mut c_void
}

/// Runs `f` on the instance behind `c`: `refused` for NULL or a pointer that is not one of the
/// instances tagged `tag` (there is no logger to report to), and for a panic anywhere in `f`.
///
/// # Safety
/// `c` is NULL or a pointer returned by `into_handle::<T>` and not yet freed.
pub unsafe fn with<T, R: Copy>(c: *mut c_void, tag: u64, refused: R, f: impl FnOnce(&mut T) -> R) -> R {
    if c.is_null() {
        return refused;
    }
    // SAFETY: by the caller's contract `c` came from `into_handle::<T>` (a Box<Component<T>>) and
    // is live; the tag catches some misuse (an instance of another model or standard) on a
    // best-effort basis. The importer calls one instance from one thread at a time (FMI 2.0
    // section 2.1.5, FMI 3.0 section 2.2.2), so the exclusive borrow is unique.
    let comp = unsafe { &mut *(c as *mut Component<T>) };
    if comp.tag != tag {
        return refused;
    }
    catch_unwind(AssertUnwindSafe(|| f(&mut comp.inst))).unwrap_or(refused)
}

/// Frees the instance behind `c` (and with it every FMU state it holds).
///
/// # Safety
/// `c` is NULL or a pointer returned by `into_handle::<T>`; it is invalid afterwards.
pub unsafe fn free<T>(c: *mut c_void, tag: u64) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        let comp = c as *mut Component<T>;
        // SAFETY: `c` came from `into_handle::<T>` (caller's contract). The tag is cleared before
        // the box is dropped, so a second free of the same pointer is refused as long as the
        // allocator has not reused the memory.
        unsafe {
            if (*comp).tag == tag {
                (*comp).tag = 0;
                drop(Box::from_raw(comp));
            }
        }
    }));
}

/// # Safety
/// `p` is NULL or a NUL-terminated string valid during the call.
pub unsafe fn cstr<'a>(p: *const c_char) -> Option<&'a CStr> {
    // SAFETY: non-NULL `p` is NUL-terminated and valid during the call (caller's contract).
    (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) })
}

/// A slice from a (pointer, length) pair: NULL with n > 0 is an error naming the argument.
///
/// # Safety
/// Non-NULL `p` points to `n` initialised elements valid during the call.
pub unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], String> {
    if n == 0 {
        Ok(&[])
    } else if p.is_null() {
        Err(format!("{what} is NULL but nvr = {n}"))
    } else {
        // SAFETY: the caller's contract; n > 0 and p non-NULL were checked.
        Ok(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

/// # Safety
/// Non-NULL `p` points to `n` writable elements valid during the call, aliased by nothing else.
pub unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], String> {
    if n == 0 {
        Ok(&mut [])
    } else if p.is_null() {
        Err(format!("{what} is NULL but nvr = {n}"))
    } else {
        // SAFETY: the caller's contract; n > 0 and p non-NULL were checked.
        Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

/// The four arrays of GetDirectionalDerivative and GetAdjointDerivative (unknowns, knowns,
/// seed, sensitivity), each with its count and its name in the standard's signature.
pub type PartialArrays<'a> = (&'a [u32], &'a [u32], &'a [f64], &'a mut [f64]);

/// # Safety
/// Each non-NULL pointer points to as many elements as its count says, valid during the call;
/// `sensitivity` is aliased by nothing else.
pub unsafe fn partial_arrays<'a>(
    (unknowns, n_unknowns): (*const u32, usize),
    (knowns, n_knowns): (*const u32, usize),
    (seed, n_seed): (*const f64, usize),
    (sensitivity, n_sensitivity): (*mut f64, usize),
    names: [&str; 4],
) -> Result<PartialArrays<'a>, String> {
    // SAFETY: the caller's contract, passed on to slice and slice_mut.
    unsafe {
        Ok((
            slice(unknowns, n_unknowns, names[0])?,
            slice(knowns, n_knowns, names[1])?,
            slice(seed, n_seed, names[2])?,
            slice_mut(sensitivity, n_sensitivity, names[3])?,
        ))
    }
}

/// The `n` category names of SetDebugLogging.
///
/// # Safety
/// Non-NULL `cats` points to `n` pointers, each NULL or a NUL-terminated string, valid during
/// the call.
pub unsafe fn category_names<'a>(cats: *const *const c_char, n: usize) -> Result<Vec<&'a str>, String> {
    // SAFETY: the caller's contract.
    let ptrs = unsafe { slice(cats, n, "categories")? };
    let mut names = Vec::with_capacity(n);
    for (i, p) in ptrs.iter().enumerate() {
        // SAFETY: each pointer is NULL or a NUL-terminated string (the caller's contract).
        let s = unsafe { cstr(*p) }.and_then(|s| s.to_str().ok());
        names.push(s.ok_or_else(|| format!("category {i} is NULL or not UTF-8"))?);
    }
    Ok(names)
}

/// Declares the exported `extern "C"` entry points of a standard, each a forward to its ffi
/// function: `fn fmi2X(args of the header) -> status = call;`. The signatures stay with the
/// standard's crate (which checks each against the header's typedef); the shape of the
/// forward (unmangled symbol, one unsafe call under the importer's contract) is written once.
#[macro_export]
macro_rules! entry_points {
    ($(fn $name:ident($($arg:ident: $ty:ty),* $(,)?) $(-> $ret:ty)? = $call:expr;)*) => {
        $(
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $name($($arg: $ty),*) $(-> $ret)? {
                // SAFETY: the importer passes the arguments as the standard's header defines
                // them, and the forward's contract is the header's.
                unsafe { $call }
            }
        )*
    };
}

/// Declares the forwards of a standard's ffi module that need no pointer but the instance:
/// `pub unsafe fn name<M: Model>(c, args) -> status`, which runs `inst.method(exprs)` on the
/// instance behind `c` through the module's `with` (NULL, a foreign pointer, a panic) and maps
/// the result with the module's `status`. The module has `with`, `status` and `Model` in scope.
#[macro_export]
macro_rules! forwards {
    (
        $inst:ty => $status:ty;
        $($(#[$meta:meta])* fn $name:ident($($a:ident: $t:ty),* $(,)?) = $method:ident($($e:expr),* $(,)?);)*
    ) => {
        $(
            $(#[$meta])*
            ///
            /// # Safety
            /// `c` is NULL or an instance of this module not yet freed (see `with`).
            pub unsafe fn $name<M: Model>(c: $inst, $($a: $t),*) -> $status {
                // SAFETY: the caller's contract.
                unsafe { with::<M>(c, |inst| status(inst.$method($($e),*))) }
            }
        )*
    };
}
