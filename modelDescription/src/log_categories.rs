//! The log categories the FMU declares (`LogCategories`).

/// (name, description). To be replaced by `activearm::fmi::LOG_CATEGORIES`
/// once the FMI layer provides it, so the two cannot disagree.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    ("logStatusError", "Calls that return fmi2Error or fmi2Fatal"),
    ("logStatusWarning", "Calls that return fmi2Warning"),
    ("logCalls", "Every call of the FMI interface"),
    ("logAll", "All of the above"),
];
