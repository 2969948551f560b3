# Sources of the exec stage.
