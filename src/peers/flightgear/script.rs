//! The scripts that start FlightGear as x2c's display (the thesis's "Generate Run Script"
//! block): runfg.sh for POSIX shells and runfg.bat for Windows. Pure text.

/// What the display shows and where it starts.
#[derive(Debug, Clone, PartialEq)]
pub struct LaunchOptions {
    /// FlightGear aircraft to display (its directory name under Aircraft/).
    pub model: String,
    /// UDP port FlightGear listens on for x2c's FGNetFDM packets.
    pub fdm_port: u16,
    /// UDP port FlightGear sends its controls to, if any.
    pub ctrls_port: Option<u16>,
    /// An airport (ICAO) to start at, else the position below.
    pub airport: Option<String>,
    /// Start latitude and longitude \[deg\].
    pub lat_lon_deg: [f64; 2],
    /// Start altitude \[ft\] (an air start).
    pub altitude_ft: f64,
    /// Start heading \[deg\], true.
    pub heading_deg: f64,
    /// Where FlightGear looks for extra aircraft (`--fg-aircraft`).
    pub fg_aircraft_dir: Option<String>,
}

/// Checks the options that become command-line text.
pub fn check(o: &LaunchOptions) -> Result<(), String> {
    if o.airport.as_deref().is_some_and(|s| s.is_empty() || !s.chars().all(|c| c.is_ascii_alphanumeric())) {
        return Err("--airport must be an ICAO code (letters and digits)".into());
    }
    if o.model.is_empty() || !o.model.chars().all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c)) {
        return Err(format!("--model `{}`: a FlightGear aircraft directory name (letters, digits, - _ .)", o.model));
    }
    if !(o.lat_lon_deg[0].abs() <= 90.0 && o.lat_lon_deg[1].abs() <= 180.0) {
        return Err("--lat must be in -90..90 and --lon in -180..180".into());
    }
    Ok(())
}

/// FlightGear's options, one per element.
pub fn fg_options(o: &LaunchOptions) -> Vec<String> {
    let mut v = vec![
        format!("--aircraft={}", o.model),
        "--fdm=null".to_string(),
        format!("--native-fdm=socket,in,60,127.0.0.1,{},udp", o.fdm_port),
    ];
    if let Some(dir) = &o.fg_aircraft_dir {
        v.push(format!("--fg-aircraft={dir}"));
    }
    if let Some(p) = o.ctrls_port {
        v.push(format!("--native-ctrls=socket,out,30,127.0.0.1,{p},udp"));
    }
    match &o.airport {
        Some(icao) => v.push(format!("--airport={icao}")),
        None => {
            v.push(format!("--lat={:.6}", o.lat_lon_deg[0]));
            v.push(format!("--lon={:.6}", o.lat_lon_deg[1]));
        }
    }
    v.push(format!("--altitude={:.0}", o.altitude_ft));
    v.push(format!("--heading={:.1}", o.heading_deg));
    v.push("--in-air".to_string());
    for s in ["--disable-real-weather-fetch", "--disable-ai-traffic", "--timeofday=noon"] {
        v.push(s.to_string());
    }
    v
}

/// runfg.sh: starts fgfs (or `$FGFS`) with the options.
pub fn shell_script(aircraft_name: &str, o: &LaunchOptions) -> String {
    format!(
        "#!/bin/sh\n# Starts FlightGear as the display of x2c ({aircraft_name}). Written by `x2c fg-script`.\n\
         # Then, in another terminal: x2c fly{}\n\
         # FGFS may name the fgfs binary (Debian puts it in /usr/games).\n\
         FGFS=${{FGFS:-$(command -v fgfs || echo /usr/games/fgfs)}}\n\
         exec \"$FGFS\" \\\n  {} \\\n  \"$@\"\n",
        if o.ctrls_port.is_some() { " --input fg-ctrls" } else { "" },
        fg_options(o).join(" \\\n  ")
    )
}

/// runfg.bat: the same for Windows (CRLF line ends).
pub fn batch_script(aircraft_name: &str, o: &LaunchOptions) -> String {
    format!(
        "@echo off\r\nREM Starts FlightGear as the display of x2c ({aircraft_name}). Written by `x2c fg-script`.\r\n\
         REM Set FGFS to fgfs.exe if it is not on the PATH.\r\n\
         if \"%FGFS%\"==\"\" set FGFS=fgfs.exe\r\n\
         \"%FGFS%\" {} %*\r\n",
        fg_options(o).join(" ")
    )
}
