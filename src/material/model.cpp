// placeholder: implemented by the [model] issue
