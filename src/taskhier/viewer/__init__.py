"""HTML viewers of matches and episodes: one self-contained page each (`page`), the shared
player shell (``player.js``), the soccer field (`soccer`) and the live monitor (`monitor`)."""
