//! The intro script's timeline over the game (F4): while it is open the
//! script shows the timeline's frame, not the tick's, so the scene
//! follows the scrubbed cursor; a bar dragged there is written back to
//! `intro.script` and reloaded, as an edit made in a text editor is.

use zoetrope::Input;

use super::Meadow;
use super::verbs::TOAST_TICKS;

impl Meadow {
    /// The frame the script shows: the timeline's cursor while it is
    /// open, else the tick.
    pub(super) fn script_frame(&self) -> u32 {
        if self.timeline.is_open() {
            self.timeline.frame()
        } else {
            u32::try_from(self.tick).unwrap_or(u32::MAX)
        }
    }

    /// The timeline's tick: the file watched, the overlay's keys and
    /// drags, the script swapped when it changed, the overlay redrawn.
    pub(super) fn follow_timeline(&mut self, input: &Input) {
        match self
            .timeline
            .update(input, input.cursor_layer(&self.camera))
        {
            Ok(true) => self.script.replace_script(self.timeline.script().clone()),
            Ok(false) => {}
            Err(e) => {
                // The whole report (every error, with carets) for the
                // terminal; the screen says where to look.
                eprintln!("meadow: {}", e.to_string().trim_end());
                self.toast = Some(("script: see the terminal".into(), self.tick + TOAST_TICKS));
            }
        }
        if let Err(e) = self.timeline.draw(&mut self.file, "timeline") {
            eprintln!("meadow: timeline: {e}");
        }
    }
}
