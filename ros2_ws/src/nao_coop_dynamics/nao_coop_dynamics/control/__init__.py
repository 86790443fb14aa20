"""The controller's laws (4 and k motors) and the checks of a scheme switch."""
