fn main() {
    println!("grasplan {}", env!("CARGO_PKG_VERSION"));
}
