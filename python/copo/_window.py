"""A window that shows RGB frames, for render_mode="human" (Tk, from Debian's python3-tk)."""

import os


class NoDisplayError(RuntimeError):
    """render_mode="human" was asked for where no window can be opened."""


class Window:
    """Window(title): show(rgb) draws an H x W x 3 uint8 frame; close() removes the window.

    Opening fails with NoDisplayError, saying why, when there is no X display ($DISPLAY
    unset or unreachable) or no Tk.
    """

    def __init__(self, title):
        display = os.environ.get("DISPLAY")
        if not display:
            raise NoDisplayError(
                "render_mode='human' needs a display, and $DISPLAY is not set (run on a "
                "desktop or under xvfb-run); render_mode='rgb_array' gives the frames as arrays")
        try:
            import tkinter
        except ImportError as e:
            raise NoDisplayError(f"render_mode='human' needs Tk (apt-get install python3-tk): "
                                 f"{e}") from None
        self._tk = tkinter
        try:
            self._root = tkinter.Tk(className="copo")
        except tkinter.TclError as e:
            raise NoDisplayError(f"render_mode='human': cannot open a window on display "
                                 f"{display!r}: {e}") from None
        self._root.title(title)
        self._label = tkinter.Label(self._root, borderwidth=0, highlightthickness=0)
        self._label.pack()
        self._photo = None
        self.frames_shown = 0

    def show(self, rgb):
        """Draws the frame and processes the window's events; returns at once."""
        h, w, _ = rgb.shape
        # Binary PPM: Tk decodes it without any imaging library.
        ppm = b"P6 %d %d 255\n" % (w, h) + rgb.tobytes()
        photo = self._tk.PhotoImage(master=self._root, data=ppm, format="PPM")
        self._label.configure(image=photo)
        self._photo = photo  # Tk keeps no reference of its own
        self._root.update()
        self.frames_shown += 1

    def geometry(self):
        """(x, y, width, height) of the frame on the screen."""
        self._root.update()
        return (self._label.winfo_rootx(), self._label.winfo_rooty(), self._label.winfo_width(),
                self._label.winfo_height())

    def close(self):
        """Removes the window (a second call does nothing)."""
        if self._root is not None:
            try:
                self._root.destroy()
            except self._tk.TclError:
                pass  # already closed by the user
            self._root = None
