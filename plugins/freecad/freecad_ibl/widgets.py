"""Qt pieces the workbench's panels share."""

from PySide import QtGui

#: The file dialogs' filter for probes and photographs: what libibl reads as HDR.
HDR_IMAGES = "HDR images (*.exr *.hdr *.pfm *.tif *.tiff);;All files (*)"


def browse_row(edit, choose):
    """A line edit with a "..." button beside it that fills it from `choose()` (or leaves it)."""
    row = QtGui.QWidget()
    layout = QtGui.QHBoxLayout(row)
    layout.setContentsMargins(0, 0, 0, 0)
    button = QtGui.QPushButton("...")

    def pick():
        chosen = choose()
        if chosen:
            edit.setText(chosen)

    button.clicked.connect(pick)
    layout.addWidget(edit)
    layout.addWidget(button)
    return row
