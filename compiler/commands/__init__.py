"""The commands of `tgc`, a module each (a group: `scene`, `sat`), each owning its arguments
(`register`) and its function; tgc.cli registers them."""
