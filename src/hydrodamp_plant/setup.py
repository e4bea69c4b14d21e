from setuptools import find_packages, setup

package_name = 'hydrodamp_plant'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='hydrodamp developers',
    maintainer_email='hydrodamp@example.com',
    description="Nonlinear lumped-parameter simulator of valve-controlled hydraulic machines (crane) publishing what the real sensors would.",
    license='Apache-2.0',
    extras_require={'test': ['pytest']},
    entry_points={
        'console_scripts': [
            'plant_node = hydrodamp_plant.plant_node:main',
            'operator = hydrodamp_plant.operator_node:main'
        ],
    },
)
